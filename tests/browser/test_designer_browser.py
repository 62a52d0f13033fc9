"""End to end in headless Chromium: design a spline with the waypoint buttons and number
fields, save it to the library, reload the page, load it back, apply it, and watch the arm
approach (mode 5 = MOVING, "approaching" on the page) and then track the new path."""

from __future__ import annotations

import os
import time
from pathlib import Path

import numpy as np
import pytest

from tests.browser.conftest import free_port
from tests.browser.test_serve_browser import screenshot, the_client, wait_until

pytestmark = pytest.mark.browser

REPO = Path(__file__).resolve().parents[2]
NAME = "browser spline"
WAYPOINT_3 = (0.12, 0.58, 0.22)


@pytest.fixture(scope="module")
def web_app(chromium_path: str, tmp_path_factory):  # type: ignore[no-untyped-def]
    from app.scenario import load_scenario
    from app.web.server import WebApp

    data = tmp_path_factory.mktemp("guidesim") / "paths"
    app = WebApp(
        load_scenario("helix-cvf"), port=free_port(), env_map=False, shadows=False, data_dir=data
    )
    yield app.start()
    app.stop()


def _choose(page, label: str, option: str) -> None:  # type: ignore[no-untyped-def]
    page.get_by_label(label, exact=True).click()
    page.get_by_role("option", name=option, exact=True).click()


def _text_box(page, label: str):  # type: ignore[no-untyped-def]
    """Viser's text inputs carry no id for their label: the input beside the label."""
    return page.locator(
        f"xpath=//label[normalize-space()='{label}']/ancestor::div[1]/following-sibling::*//input"
    )


def _number(page, label: str, value: float) -> None:  # type: ignore[no-untyped-def]
    box = page.get_by_label(label, exact=True)
    box.fill(f"{value:g}")
    box.press("Enter")


def test_design_save_reload_load_apply(page, web_app) -> None:  # type: ignore[no-untyped-def]
    from paths.closest import closest

    t0 = time.monotonic()
    designer = web_app.designer
    _choose(page, "path type", "spline")
    wait_until(lambda: designer.state.kind == "spline", what="type spline")
    n0 = designer.state.n
    page.get_by_role("button", name="Add waypoint").click()
    wait_until(lambda: designer.state.n == n0 + 1, what="waypoint added")
    assert designer.state.selected == n0  # appended and selected
    for axis, value in zip("xyz", WAYPOINT_3, strict=True):
        _number(page, f"waypoint {axis} [m]", value)
    wait_until(lambda: np.allclose(designer.state.waypoints[-1], WAYPOINT_3), what="waypoint moved")
    wait_until(lambda: "can be followed" in page.inner_text("body"), what="preview check")

    save_as = _text_box(page, "save as")
    save_as.fill(NAME)
    save_as.press("Enter")
    page.get_by_role("button", name="Save designer path").click()
    wait_until(lambda: web_app.library.exists(NAME), what="saved in the library")
    saved = web_app.library.load(NAME)
    assert saved.kind == "spline"
    np.testing.assert_allclose(saved.to_spec()["params"]["waypoints"][-1], WAYPOINT_3)

    # A fresh page; the designer is changed meanwhile so that Load must restore it.
    page.reload()
    page.get_by_role("button", name="Play", exact=True).wait_for()
    designer.load_path(web_app.engine.scenario.path)
    wait_until(lambda: designer.state.kind == "helix", what="designer reset")
    wait_until(lambda: NAME in page.inner_text("body"), what="entry listed after reload")
    _choose(page, "library entry", NAME)
    page.get_by_role("button", name="Load into designer").click()
    wait_until(lambda: designer.state.kind == "spline", what="loaded into the designer")
    np.testing.assert_allclose(designer.state.waypoints[-1], WAYPOINT_3)

    page.get_by_label("waypoint x [m]", exact=True).wait_for()  # spline widgets laid out
    time.sleep(0.5)
    for _ in range(3):  # a click during a layout shift can miss the button
        page.get_by_role("button", name="Apply path").click()
        try:
            wait_until(lambda: web_app.snapshot.mode == "MOVING", timeout=4, what="mode 5")
            break
        except AssertionError:
            pass
    else:
        msg = (designer.apply_status.content, web_app.panel.message.content)
        raise AssertionError(f"no approach (mode 5) after Apply: {msg}")
    wait_until(lambda: "approaching" in page.inner_text("body"), timeout=10, what="approaching")
    assert web_app.engine.scenario.path.to_spec()["params"] == saved.to_spec()["params"]
    wait_until(lambda: web_app.snapshot.mode != "MOVING", timeout=30, what="approach done")
    time.sleep(1.0)
    path = web_app.engine.scenario.path
    dists = []
    for _ in range(10):
        _, d = closest(path, web_app.snapshot.tcp[None])
        dists.append(float(d[0]))
        time.sleep(0.1)
    print(f"TCP to the new path: max {max(dists) * 1e3:.3f} mm")
    assert max(dists) < 5e-4, dists
    wait_until(lambda: "tracking" in page.inner_text("body"), what="tracking status")

    client = the_client(web_app)
    client.camera.position = (0.95, -0.62, 0.78)  # the whole arm, the path and the preview
    client.camera.look_at = (0.12, 0.32, 0.22)
    client.camera.up_direction = (0.0, 0.0, 1.0)
    for close in page.locator(".mantine-Notification-closeButton").all():
        close.click()  # "software WebGL" notice
    page.get_by_text("path type", exact=True).scroll_into_view_if_needed()
    time.sleep(2.0)
    screenshot(page, Path(os.environ.get("TMPDIR", "/tmp")) / "designer.png")
    if os.environ.get("GUIDESIM_WRITE_SCREENSHOT"):
        screenshot(page, REPO / "docs" / "screenshot.png")
    print(f"designer browser test: {time.monotonic() - t0:.1f} s")
