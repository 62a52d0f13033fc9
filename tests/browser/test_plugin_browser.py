"""End to end in headless Chromium: a plug-in inner loop loaded from a file (the example)
is in the browser's controller list; choosing it switches the running controller and shows
its own gain folder, built from its parameter declarations; a gain typed there reaches it."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.browser.conftest import free_port
from tests.browser.test_serve_browser import wait_until

pytestmark = pytest.mark.browser

REPO = Path(__file__).resolve().parents[2]
SPEC = str(REPO / "examples" / "custom_inner_loop.py") + ":PIDGravity"
LABEL = "PIDGravity (custom_inner_loop.py)"


@pytest.fixture(scope="module")
def web_app(chromium_path: str, tmp_path_factory):  # type: ignore[no-untyped-def]
    from app.scenario import load_scenario
    from app.web.server import WebApp
    from controllers.registry import resolve_inner

    resolve_inner(SPEC)  # what `guidesim serve --inner FILE.py:Class` does first
    data = tmp_path_factory.mktemp("guidesim") / "paths"
    app = WebApp(
        load_scenario("helix-cvf"), port=free_port(), env_map=False, shadows=False, data_dir=data
    )
    yield app.start()
    app.stop()


def test_plugin_in_the_controller_list_with_its_gain_folder(page, web_app) -> None:  # type: ignore[no-untyped-def]
    from app.web.gain_folders import controller_options

    assert controller_options()[LABEL] == SPEC
    page.get_by_text("Inner loop", exact=True).click()  # the folder starts collapsed
    page.get_by_label("controller", exact=True).click()
    page.get_by_role("option", name=LABEL, exact=True).click()
    wait_until(lambda: web_app.engine.inner == SPEC, what="plug-in running")
    ctrl = web_app.engine.sim.controller
    assert type(ctrl.inner._obj).__name__ == "PIDGravity"  # behind the run-time guard
    folder = page.get_by_text("Gains: " + LABEL, exact=True)
    folder.wait_for()  # its folder is shown (the SMC's is hidden)
    wait_until(lambda: not page.get_by_text("Gains: smc", exact=True).is_visible(), what="hide")
    box = page.get_by_label("k_i [1/s³]", exact=True)
    box.fill("35")
    box.press("Enter")
    wait_until(lambda: web_app.engine.params.group("pid_gravity").ki == 35.0, what="ki = 35")
    wait_until(lambda: web_app.engine.sim.controller.inner.params.ki == 35.0, what="live")
    assert web_app.engine.playing and web_app.engine.diverged == 0
