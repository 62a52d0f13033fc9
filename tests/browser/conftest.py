"""Fixtures for the end-to-end tests: headless Chromium against an in-process server.

Chromium is looked up at ``$GUIDESIM_CHROMIUM``, ``/usr/bin/chromium`` or on PATH. Without
it the tests skip, unless ``GUIDESIM_REQUIRE_BROWSER`` is set: then they fail.
"""

from __future__ import annotations

import os
import socket
from collections.abc import Iterator

import pytest

from app.web.browser import CHROMIUM_ARGS, VIEWPORT, find_chromium


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture(scope="module")
def chromium_path() -> str:
    path = find_chromium()
    if path is None:
        msg = "no Chromium found (set GUIDESIM_CHROMIUM or install the chromium package)"
        if os.environ.get("GUIDESIM_REQUIRE_BROWSER"):
            pytest.fail(f"GUIDESIM_REQUIRE_BROWSER is set but {msg}")
        pytest.skip(msg)
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        if os.environ.get("GUIDESIM_REQUIRE_BROWSER"):
            pytest.fail("GUIDESIM_REQUIRE_BROWSER is set but playwright is not installed")
        pytest.skip("playwright is not installed")
    return path


@pytest.fixture(scope="module")
def web_app(chromium_path: str):  # type: ignore[no-untyped-def]
    from app.scenario import load_scenario
    from app.web.server import WebApp

    # no shadows: in software WebGL they cost most of a frame (app/web/view.py); one test
    # switches them on with the View folder
    app = WebApp(load_scenario("helix-cvf"), port=free_port(), env_map=False, shadows=False)
    app.start()
    yield app
    app.stop()


@pytest.fixture(scope="module")
def page(chromium_path: str, web_app) -> Iterator:  # type: ignore[no-untyped-def]
    from playwright.sync_api import sync_playwright

    with sync_playwright() as pw:
        browser = pw.chromium.launch(executable_path=chromium_path, args=CHROMIUM_ARGS)
        pg = browser.new_page(viewport=VIEWPORT)
        pg.set_default_timeout(60_000)
        pg.goto(web_app.url)
        pg.get_by_role("button", name="Play", exact=True).wait_for()
        yield pg
        browser.close()
