"""End to end in headless Chromium: record a short session in the Recording panel, then
"Compare this session" against two controllers; the comparison is written to the data dir's
compare/ folder and compare.html arrives as a download."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.browser.conftest import free_port
from tests.browser.test_serve_browser import wait_until

pytestmark = pytest.mark.browser


@pytest.fixture(scope="module")
def web_app(chromium_path: str, tmp_path_factory):  # type: ignore[no-untyped-def]
    from app.scenario import load_scenario
    from app.web.server import WebApp

    data = tmp_path_factory.mktemp("guidesim") / "paths"
    app = WebApp(
        load_scenario("linear"), port=free_port(), env_map=False, shadows=False, data_dir=data
    )
    yield app.start()
    app.stop()


def test_compare_this_session(page, web_app) -> None:  # type: ignore[no-untyped-def]
    from app.web.compare_panel import compare_dir_for

    panel = web_app.recording_panel
    page.get_by_text("Recording", exact=True).click()
    page.get_by_role("button", name="Record", exact=True).click()
    wait_until(lambda: panel.recording, what="recording")
    wait_until(lambda: web_app.engine.sim.ticks > 800, timeout=60, what="0.8 s recorded")
    page.get_by_role("button", name="Stop recording").click()
    wait_until(lambda: panel.session is not None and not panel.recording, what="stopped")
    page.get_by_text("Compare this session", exact=True).first.click()  # the folder
    page.get_by_label("fosmc-bl", exact=True).uncheck()
    wait_until(lambda: panel.compare.inners() == ["smc", "computed-torque"], what="chosen")
    page.get_by_role("button", name="Compare this session").click()
    wait_until(
        lambda: "comparison written" in panel.message.content or "Refused" in panel.message.content,
        timeout=240,
        what="the comparison",
    )
    assert "comparison written" in panel.message.content, panel.message.content
    # Viser offers a download as a link in a notification
    link = page.get_by_role("link", name="compare.html")
    with page.expect_download(timeout=60_000) as dl:
        link.click()
    assert dl.value.suggested_filename == "compare.html"
    assert "<table>" in Path(dl.value.path()).read_text("utf-8")
    folders = list(compare_dir_for(panel.sessions_dir).iterdir())
    assert len(folders) == 1
    text = (folders[0] / "compare.md").read_text()
    assert "| `smc` |" in text and "| `computed-torque` |" in text
