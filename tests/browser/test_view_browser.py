"""End to end in headless Chromium: the default view frames the path and the tool, the HUD
stays in view, Follow keeps the tool centred, a lesson step ticks off after a real mouse
push, and every control carries a hint.

The projection uses the camera pose the browser reports back (``client.camera``: position,
orientation, vertical field of view), not the framing code's own numbers."""

from __future__ import annotations

import os
import time

import numpy as np
import pytest

from app.web import commands as cmd
from app.web.view import path_points
from tests.browser.test_serve_browser import (
    REPO,
    _drag,
    project,
    screenshot_png,
    the_client,
    wait_until,
)

pytestmark = pytest.mark.browser


def projected(web_app, page) -> tuple[np.ndarray, np.ndarray]:  # type: ignore[no-untyped-def]
    """Pixels of the path samples, and of the tool (TCP and the top of the tool body, which
    the framing keeps in view too), in the browser's reported camera."""
    from app.web.view import TOOL_TOP_M

    client = the_client(web_app)
    w, h = page.viewport_size["width"], page.viewport_size["height"]
    pts = path_points(web_app.engine.scenario.path)
    uv = np.array([project(client, p, w, h) for p in pts])
    tcp = np.asarray(web_app.snapshot.tcp, dtype=float)
    return uv, np.array([project(client, p, w, h) for p in (tcp, tcp + TOOL_TOP_M)])


def panel_left(page) -> float:  # type: ignore[no-untyped-def]
    """x [px] of the control panel's left edge (the panel floats over the canvas)."""
    box = page.get_by_role("button", name="Frame the path").bounding_box()
    return float(box["x"]) - 12.0


def check_framed(web_app, page, label: str, min_height: float = 0.25) -> float:  # type: ignore[no-untyped-def]
    """Path and tool inside the canvas left of the panel; their vertical span at least
    ``min_height`` of the view height, and one of their spans at least half the free room."""
    w, h = page.viewport_size["width"], page.viewport_size["height"]
    uv, tool = projected(web_app, page)
    right = panel_left(page)
    every = np.vstack([uv, tool])
    assert every[:, 0].min() >= 0 and every[:, 0].max() <= right, f"{label}: x {every[:, 0]}"
    assert every[:, 1].min() >= 0 and every[:, 1].max() <= h, f"{label}: y {every[:, 1]}"
    frac = float(np.ptp(every[:, 1])) / h
    wide = float(np.ptp(every[:, 0])) / right
    print(f"{label}: {w}x{h} path+tool span {frac:.2f} of the view height, "
          f"{wide:.2f} of the width left of the panel")  # fmt: skip
    assert frac >= min_height, f"{label}: path and tool span only {frac:.2f} of the view height"
    assert max(frac, wide) >= 0.5, f"{label}: path and tool look small ({frac:.2f}, {wide:.2f})"
    return frac


def camera_settled(web_app, near_m: float = 2.0) -> bool:  # type: ignore[no-untyped-def]
    """The browser reported a camera within ``near_m`` of the pose the framing asks for
    (viser's default camera sits 4.6 m from the path)."""
    from app.web.framing import frame_points
    from app.web.view import TOOL_TOP_M

    client = the_client(web_app)
    cam = client.camera
    tcp = web_app.snapshot.tcp
    pts = np.vstack([path_points(web_app.engine.scenario.path), tcp, tcp + TOOL_TOP_M])
    want = frame_points(pts, cam.image_width or 1280, cam.image_height or 800).position
    return float(np.linalg.norm(np.asarray(cam.position) - want)) < near_m


def docs_screenshot(page, name: str) -> None:  # type: ignore[no-untyped-def]
    """With GUIDESIM_WRITE_SCREENSHOT set: docs/NAME, without the software-WebGL notice."""
    if not os.environ.get("GUIDESIM_WRITE_SCREENSHOT"):
        return
    hide = "document.querySelectorAll('.mantine-Notification-root')"
    page.evaluate(f"() => {hide}.forEach(e => e.style.visibility = 'hidden')")
    time.sleep(0.5)
    (REPO / "docs" / name).write_bytes(screenshot_png(page))
    page.evaluate(f"() => {hide}.forEach(e => e.style.visibility = '')")


def test_default_view_frames_path_and_tool(page, web_app) -> None:  # type: ignore[no-untyped-def]
    wait_until(lambda: camera_settled(web_app), what="framed camera")
    time.sleep(1.0)
    check_framed(web_app, page, "on connect")
    docs_screenshot(page, "page.png")


def test_frame_button_at_1920x1080_and_a_new_scenario_reframes(page, web_app) -> None:  # type: ignore[no-untyped-def]
    client = the_client(web_app)
    # paused: the tool the check projects is the tool the button framed (the helix-cvf robot
    # moves several cm in the seconds the browser takes to apply and report the camera)
    web_app.put(cmd.Pause())
    wait_until(lambda: not web_app.snapshot.playing, what="paused")
    page.set_viewport_size({"width": 1920, "height": 1080})
    wait_until(lambda: client.camera.image_width == 1920, what="browser reports 1920 px")
    page.get_by_role("button", name="Frame the path").click()
    time.sleep(2.0)
    check_framed(web_app, page, "Frame the path")
    web_app.put(cmd.Play())
    page.set_viewport_size({"width": 1280, "height": 800})
    wait_until(lambda: client.camera.image_width == 1280, what="browser reports 1280 px")
    web_app.put(cmd.LoadScenario("linear"))
    wait_until(lambda: web_app.engine.scenario.name == "linear", what="linear loaded")
    time.sleep(2.5)  # the publisher re-frames; the browser applies it and reports back
    check_framed(web_app, page, "linear", min_height=0.0)  # a level line: it is flat
    web_app.put(cmd.LoadScenario("helix-cvf"))
    wait_until(lambda: web_app.engine.scenario.name == "helix-cvf", what="helix back")
    time.sleep(2.5)
    check_framed(web_app, page, "helix again")


def in_viewport(page, element_id: str) -> bool:  # type: ignore[no-untyped-def]
    """The element's client rectangle lies inside the window (Playwright's bounding_box
    gives None for viser's floating panels, so ask the page)."""
    x, y, w, h, vw, vh = page.evaluate(
        "id => { const r = document.getElementById(id).getBoundingClientRect();"
        " return [r.x, r.y, r.width, r.height, window.innerWidth, window.innerHeight]; }",
        element_id,
    )
    return w > 0 and h > 0 and x >= 0 and y >= 0 and x + w <= vw and y + h <= vh


def test_hud_shows_s_and_mode_without_scrolling(page, web_app) -> None:  # type: ignore[no-untyped-def]
    hud = page.locator("#guidesim-hud")
    hud.wait_for()
    assert in_viewport(page, "guidesim-hud")
    # Scroll the control panel far down: the HUD stays where it is.
    box = page.get_by_role("button", name="Play", exact=True).bounding_box()
    page.mouse.move(box["x"] + 20, box["y"] + 5)
    for _ in range(10):
        page.mouse.wheel(0, 800)
    time.sleep(0.5)
    assert in_viewport(page, "guidesim-hud"), "the HUD scrolled out of view with the panel"
    text = hud.inner_text()
    assert "mode" in text and "s " in text and "of 650" in text, text
    s_shown = float(hud.get_attribute("data-s"))
    assert abs(s_shown - web_app.snapshot.s) < 0.1
    for _ in range(10):
        page.mouse.wheel(0, -800)


def test_follow_keeps_the_tool_centred(page, web_app) -> None:  # type: ignore[no-untyped-def]
    client = the_client(web_app)
    web_app.put(cmd.Reset())
    page.get_by_role("button", name="Follow the tool").click()
    wait_until(lambda: client.client_id in web_app.view.following, what="following")
    time.sleep(3.0)  # the tool moves along the helix meanwhile (CVF)
    look = np.asarray(client.camera.look_at)
    gap = float(np.linalg.norm(look - web_app.snapshot.tcp))
    print(f"follow: look-at {gap * 1e3:.1f} mm from the tool")
    assert gap < 0.03, f"the camera looks {gap * 1e3:.0f} mm away from the tool"
    page.get_by_role("button", name="Follow the tool").click()
    wait_until(lambda: client.client_id not in web_app.view.following, what="stopped")


def test_lesson_step_ticks_off_after_a_mouse_push(page, web_app) -> None:  # type: ignore[no-untyped-def]
    page.get_by_label("lesson", exact=True).click()
    option = page.get_by_role("option", name="Force-applied motion (FAM)", exact=True)
    option.click(no_wait_after=True)
    wait_until(lambda: web_app.lessons.pick.value == "Force-applied motion (FAM)", what="pick")
    page.get_by_role("button", name="Start lesson").click(no_wait_after=True)
    lessons = web_app.lessons
    wait_until(lambda: lessons.watch is not None and lessons.watch.s0 is not None, what="armed")
    wait_until(lambda: abs(web_app.snapshot.v) < 1e-4, what="FAM: holding still")
    hud = page.locator("#guidesim-hud")
    wait_until(lambda: "Drag the red arrow" in hud.inner_text(), what="task in the HUD")
    assert not lessons.step_done
    time.sleep(1.0)
    assert not lessons.step_done, "the step ticked off before any push"
    result = _drag(page, web_app, axis=0, hold_s=3.0, pixels=110.0, camera=side_view)
    print("lesson drag", result)
    assert result["s_after"] > result["s0"], f"the drag did not move the tool forward: {result}"
    wait_until(lambda: lessons.step_done, timeout=5, what="step 1 ticked off")
    wait_until(lambda: "✓ done" in hud.inner_text(), what="tick in the HUD")
    wait_until(lambda: "Done:" in page.inner_text("body"), what="tick in the Lessons card")
    # Frame the path after the drag's close-up: the browser reports the framed camera.
    client = the_client(web_app)
    page.get_by_role("button", name="Frame the path").click(no_wait_after=True)
    wait_until(lambda: camera_settled(web_app, near_m=0.05), what="re-framed after the drag")
    time.sleep(1.0)
    check_framed(web_app, page, "framed after the lesson drag")
    assert client.client_id not in web_app.view.following
    docs_screenshot(page, "lesson.png")


def side_view(tcp: np.ndarray, R: np.ndarray) -> np.ndarray:
    """A camera position that sees the path tangent t across the screen: level with the
    tool's side, away from the robot base, a little above."""
    z = np.array([0.0, 0.0, 1.0])
    side = np.cross(z, R[:, 0])
    side /= np.linalg.norm(side)
    if side[:2] @ tcp[:2] < 0:  # away from the base at the origin
        side = -side
    return tcp + 0.45 * side + 0.25 * z


def canvas_picture(page) -> np.ndarray:  # type: ignore[no-untyped-def]
    """(h, w, 3) pixels [0..1] of the canvas left of the panel and above the HUD."""
    import io

    import matplotlib.image

    from app.web.framing import HUD_PX

    img = matplotlib.image.imread(io.BytesIO(screenshot_png(page)), format="png")
    return img[: int(img.shape[0] - HUD_PX), : int(panel_left(page)), :3]


def test_shadows_box_draws_the_robots_shadow(page, web_app) -> None:  # type: ignore[no-untyped-def]
    """The View folder's Shadows box (off in this fixture): ticked, the robot's shadow appears
    on the floor and the picture changes; unticked, it is the first picture again. The robot
    is paused, so only the shadow can change the picture."""
    box = page.get_by_label("Shadows", exact=True)
    assert not box.is_checked()
    web_app.put(cmd.Pause())
    wait_until(lambda: not web_app.snapshot.playing, what="paused")
    time.sleep(2.0)
    before = canvas_picture(page)
    box.check()
    wait_until(lambda: web_app.view.shadows._sent is True, what="shadows sent")
    time.sleep(3.0)  # a few frames (software WebGL draws ~2 a second with shadows)
    shadowed = canvas_picture(page)
    box.uncheck()
    wait_until(lambda: web_app.view.shadows._sent is False, what="shadows off sent")
    time.sleep(2.0)
    after = canvas_picture(page)
    web_app.put(cmd.Play())
    darker = float(np.mean(before.sum(axis=2) - shadowed.sum(axis=2) > 0.15))
    back = float(np.mean(np.abs(before - after).sum(axis=2) > 0.15))
    print(f"shadows: {darker:.4f} of the canvas darker with them, {back:.4f} changed after")
    assert darker > 0.002, f"ticking Shadows darkened only {darker:.4f} of the canvas"
    assert back < 0.2 * darker, f"unticked, {back:.4f} of the canvas still differs"


def test_every_control_has_a_hint(page, web_app) -> None:  # type: ignore[no-untyped-def]
    """Every input the page shows (buttons, dropdowns, numbers, sliders, texts, checkboxes,
    uploads) has a non-empty hint; collected from the server's GUI registry."""
    handles = list(web_app.server.gui._gui_input_handle_from_uuid.values())
    assert len(handles) > 50
    missing = sorted({h.label for h in handles if not (h.hint or "").strip()})
    assert not missing, f"{len(missing)} controls without a hint: {missing}"
