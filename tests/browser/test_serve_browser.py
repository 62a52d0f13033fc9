"""End to end in headless Chromium: the page connects, widget changes reach the simulation
(checked on the in-process server), invalid values are refused, and a real mouse drag of the
force gizmo along the path tangent advances s while a drag along the normal does not."""

from __future__ import annotations

import base64
import os
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from app.web import commands as cmd

pytestmark = pytest.mark.browser

REPO = Path(__file__).resolve().parents[2]


def wait_until(pred: Callable[[], bool], timeout: float = 20.0, what: str = "") -> None:
    t_end = time.monotonic() + timeout
    while time.monotonic() < t_end:
        if pred():
            return
        time.sleep(0.05)
    raise AssertionError(f"timed out waiting for {what or pred}")


def screenshot_png(page) -> bytes:  # type: ignore[no-untyped-def]
    """The page as PNG bytes, by CDP: Playwright's own screenshot waits on web fonts, which
    never load offline."""
    cdp = page.context.new_cdp_session(page)
    data = cdp.send("Page.captureScreenshot", {"format": "png"})["data"]
    cdp.detach()  # a CDP session left attached stalls Playwright's later clicks
    return base64.b64decode(data)


def screenshot(page, path: Path) -> None:  # type: ignore[no-untyped-def]
    path.write_bytes(screenshot_png(page))


def the_client(web_app):  # type: ignore[no-untyped-def]
    clients = list(web_app.server.get_clients().values())
    assert len(clients) == 1
    return clients[0]


def project(client, p_world: np.ndarray, width: int, height: int) -> np.ndarray:  # type: ignore[no-untyped-def]
    """Pixel (u, v) of a world point through the client's camera (OpenCV convention)."""
    import viser.transforms as vtf

    cam = client.camera
    R = vtf.SO3(np.asarray(cam.wxyz)).as_matrix()
    pc = R.T @ (np.asarray(p_world) - np.asarray(cam.position))
    f = 0.5 * height / np.tan(0.5 * cam.fov)
    return np.array([0.5 * width + f * pc[0] / pc[2], 0.5 * height + f * pc[1] / pc[2]])


def test_page_connects(page, web_app) -> None:  # type: ignore[no-untyped-def]
    assert the_client(web_app) is not None
    wait_until(lambda: "mode" in page.inner_text("body"), what="status line")
    wait_until(lambda: web_app.snapshot.rtf > 0.9, what="sim running in real time")


def test_number_and_slider_reach_simulation(page, web_app) -> None:  # type: ignore[no-untyped-def]
    box = page.get_by_label("f_v [N]")
    box.fill("25")
    box.press("Enter")
    wait_until(lambda: web_app.engine.params.admittance.f_v == 25.0, what="f_v = 25")
    wait_until(lambda: web_app.engine.sim.controller.params.admittance.f_v == 25.0, what="ramp")
    sliders = page.get_by_role("slider")  # speed, c_min, c_max
    c_min0 = web_app.engine.params.admittance.c_min
    sliders.nth(1).focus()
    page.keyboard.press("ArrowRight")
    wait_until(lambda: web_app.engine.params.admittance.c_min > c_min0, what="c_min up")


def test_invalid_value_refused_and_reset(page, web_app) -> None:  # type: ignore[no-untyped-def]
    box = page.get_by_label("f̄ [N]")
    box.fill("400")  # top speed 400/c_min > the ISO limit
    box.press("Enter")
    wait_until(lambda: "Refused" in page.inner_text("body"), what="refusal message")
    assert web_app.engine.params.admittance.f_bar == 80.0
    wait_until(lambda: box.input_value() == "80", what="widget reset to 80")


def _settle_fam(web_app) -> None:  # type: ignore[no-untyped-def]
    """Only the human moves the robot (FAM); wait until it stands still mid-path. Earlier
    tests let it run with a virtual force, and on a slow machine it may have reached the goal,
    where a forward push is rightly refused: restart, let it run to s ≈ 0.2, then hold."""
    web_app.put(cmd.SetSettings({"admittance.f_v": 40.0, "admittance.f_th": 1.2}))
    web_app.put(cmd.Reset())
    wait_until(lambda: web_app.snapshot.s < 0.01, what="restarted")  # not a stale snapshot
    wait_until(lambda: 0.15 < web_app.snapshot.s < 0.5, timeout=30, what="mid-path")
    web_app.put(cmd.SetSettings({"admittance.f_v": 0.0}))
    wait_until(lambda: abs(web_app.snapshot.v) < 1e-4, what="robot at rest")


def _drag(page, web_app, axis: int, hold_s: float = 2.5, pixels: float = 70.0, camera=None) -> dict:  # type: ignore[no-untyped-def]
    """Grab the gizmo's arrow ``axis`` (0 = t, 1 = n) with the mouse, pull, hold, release.
    ``camera(tcp, R_tnb)`` gives the camera position for the drag (default: in front)."""
    client = the_client(web_app)
    snap = web_app.snapshot
    from app.web.snapshot import hand_point

    tcp, R = hand_point(snap), snap.R_tnb  # the gizmo sits at the hand point on the tool
    pos = tcp + np.array([0.0, -0.45, 0.35]) if camera is None else camera(tcp, R)
    client.camera.position = pos
    client.camera.look_at = tcp
    client.camera.up_direction = (0.0, 0.0, 1.0)
    time.sleep(1.5)  # camera applied and a few frames drawn
    w, h = page.viewport_size["width"], page.viewport_size["height"]
    origin = project(client, tcp, w, h)
    gizmo = web_app.gizmos.by_client[client.client_id]
    from app.web.gizmos import GIZMO_SCALE

    for frac in (0.6, 0.75, 0.45, 0.85, 0.35):
        grab = project(client, tcp + frac * GIZMO_SCALE * R[:, axis], w, h)
        direction = grab - origin
        direction /= np.linalg.norm(direction)
        page.mouse.move(*grab)
        page.mouse.down()
        page.mouse.move(*(grab + 0.3 * pixels * direction), steps=4)
        time.sleep(0.3)
        if gizmo.dragging:
            break
        page.mouse.up()
        time.sleep(0.3)
    else:
        raise AssertionError("could not grab the gizmo arrow with the mouse")
    s0 = web_app.snapshot.s
    page.mouse.move(*(grab + pixels * direction), steps=8)
    wait_until(lambda: web_app.engine.hands.anchors, timeout=5, what="spring attached")
    time.sleep(hold_s)
    held = web_app.snapshot
    page.mouse.up()
    wait_until(lambda: not web_app.engine.hands.anchors, timeout=5, what="push released")
    wait_until(lambda: not web_app.snapshot.push.any(), timeout=5, what="push zero")
    time.sleep(1.0)
    return {
        "s0": s0,
        "s_held": held.s,
        "s_after": web_app.snapshot.s,
        "f_tnb": held.f_tnb,
        "mode": held.mode,
        "f_v": web_app.engine.sim.controller.params.admittance.f_v,
    }


def test_drag_along_tangent_advances_and_normal_does_not(page, web_app, tmp_path) -> None:  # type: ignore[no-untyped-def]
    _settle_fam(web_app)
    tangent = _drag(page, web_app, axis=0)
    ds_t = tangent["s_after"] - tangent["s0"]
    assert abs(ds_t) > 0.005, f"tangential drag moved s by only {ds_t:.5f}: {tangent}"
    wait_until(lambda: abs(web_app.snapshot.v) < 2e-3, what="stops after release")
    s_rest = web_app.snapshot.s
    time.sleep(0.5)
    assert abs(web_app.snapshot.s - s_rest) < 1e-3, "s kept moving after release"
    print("tangent drag", tangent)
    normal = _drag(page, web_app, axis=1)
    print("normal drag", normal)
    ds_n = normal["s_after"] - normal["s0"]
    assert abs(normal["f_tnb"][1]) > 3.0, f"normal drag gave no normal force: {normal}"
    assert abs(ds_n) < 0.2 * abs(ds_t), f"normal drag moved s by {ds_n:.5f} (tangent {ds_t:.5f})"
    screenshot(page, tmp_path / "serve.png")
    if os.environ.get("GUIDESIM_WRITE_SCREENSHOT"):
        screenshot(page, REPO / "docs" / "screenshot.png")
