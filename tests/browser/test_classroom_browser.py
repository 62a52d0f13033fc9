"""The classroom in headless Chromium: a page without a code is refused; two students (two
browser contexts, so two seats) join by name and get different robots (a real mouse drag on
one pushes only that one); the teacher's preset reaches both; a locked student cannot
change f_v; the teacher's "show" puts one student's robot on the other's page and back."""

from __future__ import annotations

import time
from collections.abc import Callable, Iterator
from typing import Any

import numpy as np
import pytest

from app.classroom.app import ClassroomApp
from tests.browser.conftest import free_port
from tests.browser.test_serve_browser import project
from tests.browser.test_serve_browser import wait_until as serve_wait_until

pytestmark = pytest.mark.browser

STUDENT, TEACHER = "stud-brow-1", "teach-brow-1"


def wait_until(pred: Callable[[], Any], timeout: float = 120.0, what: str = "") -> None:
    """The serve tests' wait, with a classroom's longer default (several software-rendered
    pages share the two cores)."""
    serve_wait_until(pred, timeout, what)


@pytest.fixture(scope="module")
def classroom(chromium_path: str, tmp_path_factory: pytest.TempPathFactory):  # type: ignore[no-untyped-def]
    app = ClassroomApp(
        student_code=STUDENT,
        teacher_code=TEACHER,
        port=free_port(),
        workers=1,
        data_dir=str(tmp_path_factory.mktemp("data") / "paths"),
        shadows=False,  # three software-rendered pages: shadows would cost most of each frame
    ).start()
    yield app
    app.stop()


@pytest.fixture(scope="module")
def browser(chromium_path: str) -> Iterator[Any]:
    from playwright.sync_api import sync_playwright

    from app.web.browser import CHROMIUM_ARGS

    with sync_playwright() as pw:
        b = pw.chromium.launch(executable_path=chromium_path, args=CHROMIUM_ARGS)
        yield b
        b.close()


def open_page(browser: Any, url: str) -> Any:
    from app.web.browser import VIEWPORT

    ctx = browser.new_context(viewport=VIEWPORT)  # its own cookies: its own seat
    page = ctx.new_page()
    page.set_default_timeout(90_000)
    page.goto(url)
    return page


def join(page: Any, name: str) -> None:
    # Viser's text inputs carry no id for their label: the input beside the label.
    box = page.locator(
        "xpath=//label[normalize-space()='your name']/ancestor::div[1]/following-sibling::*//input"
    )
    box.fill(name)
    box.press("Enter")
    page.get_by_role("button", name="Join", exact=True).click()
    page.get_by_role("button", name="Reset to path start", exact=True).wait_for()


@pytest.fixture(scope="module")
def pages(classroom: ClassroomApp, browser: Any) -> dict[str, Any]:
    base = f"http://127.0.0.1:{classroom.port}/?code="
    ann, bob = open_page(browser, base + STUDENT), open_page(browser, base + STUDENT)
    join(ann, "Ann")
    join(bob, "Bob")
    teacher = open_page(browser, base + TEACHER)
    # Three software-rendered pages on a busy 2-core machine: the third can take minutes.
    teacher.get_by_role("button", name="FM for all", exact=True).wait_for(timeout=300_000)
    return {"Ann": ann, "Bob": bob, "teacher": teacher}


def sid(classroom: ClassroomApp, name: str) -> str:
    found = classroom.sid_of_name(name)
    assert found is not None, name
    return found


def state(classroom: ClassroomApp, name: str) -> Any:
    return classroom.hub.sessions[sid(classroom, name)]


def page_of(classroom: ClassroomApp, name: str) -> Any:
    s = sid(classroom, name)
    return next(p for p in classroom.pages.values() if p.sid == s)


def test_page_without_code_is_refused(classroom: ClassroomApp, browser: Any) -> None:
    page = open_page(browser, f"http://127.0.0.1:{classroom.port}/")
    assert "needs a join code" in page.inner_text("body")
    assert page.get_by_role("button").count() == 0
    page.context.close()


class HandTap:
    """Notes the anchors of the hand commands that reach the hub for one session: where the
    page's gizmo was grabbed and where the mouse dragged it (world [m])."""

    def __init__(self, classroom: ClassroomApp, sid: str) -> None:
        self.anchors: list[np.ndarray] = []
        self._hub = classroom.hub
        self._orig = self._hub.command
        self._sid = sid

        def command(s: str, c: Any) -> None:
            if s == self._sid and type(c).__name__ in ("HandGrab", "HandMove"):
                self.anchors.append(np.array(c.anchor, dtype=float))
            self._orig(s, c)

        self._hub.command = command  # type: ignore[method-assign,assignment]

    def drag_axis(self) -> np.ndarray:
        """Unit direction the gizmo moved since the grab (zeros before it moved)."""
        if len(self.anchors) < 2:
            return np.zeros(3)
        d = self.anchors[-1] - self.anchors[0]
        n = float(np.linalg.norm(d))
        return d / n if n > 1e-6 else np.zeros(3)

    def close(self) -> None:
        self._hub.command = self._orig  # type: ignore[method-assign]


def rendered_frames(page: Any, n: int = 3) -> None:
    """Wait until the page has drawn ``n`` more animation frames (a slow software-WebGL
    page draws a few per second)."""
    page.evaluate(
        "n => new Promise(done => { const f = k => k ? requestAnimationFrame(() => f(k - 1))"
        " : done(); f(n); })",
        n,
    )


def aim_camera(page: Any, client: Any, look_at: np.ndarray) -> None:
    """Point the page's camera at ``look_at`` from the front and wait until the page has
    taken it (its camera reports come back to the server) and drawn from there."""
    position = look_at + np.array([0.0, -0.45, 0.35])
    client.camera.position = position
    client.camera.look_at = look_at
    client.camera.up_direction = (0.0, 0.0, 1.0)

    def taken() -> bool:
        cam = client.camera
        return bool(
            np.allclose(cam.position, position, atol=1e-4)
            and np.allclose(cam.look_at, look_at, atol=1e-4)
        )

    time.sleep(0.5)
    wait_until(taken, timeout=30, what="the page's camera")
    rendered_frames(page, 5)
    wait_until(taken, timeout=30, what="the page's camera")


def test_two_students_two_robots_a_push_moves_one(classroom: ClassroomApp, pages: dict) -> None:
    """A real mouse drag of Ann's gizmo along the path tangent pushes Ann's robot along its
    path; Bob's robot feels nothing and stays where it is.

    Why an earlier version failed under load (a push of more than 1 N that moved s by 2e-6):
    it aimed the grab at the TCP, but the gizmo sits at the hand point on the tool, 8 cm
    above it (about 60 px on screen here) with 15 cm arrows; the grabs missed, every missed
    mouse-down-and-drag orbited the page's camera, and a later try caught the *normal*
    arrow: a push across the path, which rightly leaves s alone. Now the grab aims at the
    hand point's red arrow from a camera the page has taken and drawn (re-aimed before each
    try), the drag goes in steps each drawn before the next until the page's push along t
    is well above f_th, and a grab whose drag moved the anchor off the t axis is let go and
    tried again (never counted as the push)."""
    from app.web import commands as cmd
    from app.web.gizmos import GIZMO_SCALE
    from app.web.snapshot import hand_point

    a, b = state(classroom, "Ann"), state(classroom, "Bob")
    assert a is not b
    wait_until(lambda: a.snap is not None and b.snap is not None, what="both robots")
    page, view = pages["Ann"], page_of(classroom, "Ann")
    client = view.client
    wait_until(lambda: view.scene.gizmo is not None, what="Ann's gizmo")
    # Only the human moves the robots (FAM, f_v = 0), Ann's mid-path (at the goal a forward
    # push is rightly refused, and on a slow machine she may be there): restart her, let
    # her run to s = 0.15-0.5, then hold both.
    sa, sb = sid(classroom, "Ann"), sid(classroom, "Bob")
    classroom.hub.command(sa, cmd.SetSettings({"admittance.f_v": 40.0, "admittance.f_th": 1.2}))
    classroom.hub.command(sa, cmd.Reset())
    wait_until(lambda: a.snap.s < 0.01, what="Ann restarted")
    wait_until(lambda: 0.15 < a.snap.s < 0.5, what="Ann mid-path")
    for s_ in (sa, sb):
        classroom.hub.command(s_, cmd.SetSettings({"admittance.f_v": 0.0, "admittance.f_th": 1.2}))
    wait_until(lambda: abs(a.snap.v) < 1e-4 and abs(b.snap.v) < 1e-4, what="both at rest")
    snap = a.snap
    hp, R = hand_point(snap), snap.R_tnb
    t_axis = R[:, 0]
    a_s0, b_s0 = snap.s, b.snap.s
    # The page's gizmo is at the hand point (the publisher moved it there) ...
    gizmo = view.scene.gizmo
    wait_until(
        lambda: np.linalg.norm(np.asarray(gizmo.handle.position) - hp) < 1e-4,
        what="the gizmo at Ann's hand point",
    )
    w, h = page.viewport_size["width"], page.viewport_size["height"]
    tap = HandTap(classroom, sa)
    tried = []
    try:
        for frac in (0.6, 0.75, 0.45, 0.85, 0.35):
            # ... and the page draws it from a known camera (a missed grab orbits the view).
            aim_camera(page, client, hp)
            origin = project(client, hp, w, h)
            grab = project(client, hp + frac * GIZMO_SCALE * t_axis, w, h)
            direction = (grab - origin) / np.linalg.norm(grab - origin)
            tap.anchors.clear()
            page.mouse.move(*grab)
            page.mouse.down()
            page.mouse.move(*(grab + 10 * direction), steps=2)
            try:
                wait_until(lambda: gizmo.dragging, timeout=5.0, what="grab")
            except AssertionError:
                page.mouse.up()
                tried.append((frac, "no grab"))
                time.sleep(0.5)
                continue
            # Pull in steps, each drawn by the page before the next, until the push along
            # t is well above the threshold f_th (1.2 N).
            for k in range(1, 13):
                page.mouse.move(*(grab + (10 + 10 * k) * direction), steps=2)
                rendered_frames(page, 1)
                if abs(float(a.snap.push @ t_axis)) > 5.0:
                    break
            along = abs(float(tap.drag_axis() @ t_axis))
            if along > 0.95 and abs(float(a.snap.push @ t_axis)) > 5.0:
                break
            tried.append((frac, f"drag along t {along:.2f}, push {a.snap.push.round(1)}"))
            page.mouse.up()
            wait_until(lambda: not gizmo.dragging and not a.pushing, timeout=30, what="let go")
            time.sleep(0.5)
        else:
            raise AssertionError(f"could not push Ann's gizmo along t with the mouse: {tried}")
        time.sleep(2.0)  # hold the push (the spring's anchor stays, the robot moves on)
        assert np.linalg.norm(b.snap.push) == 0.0 and not b.pushing
        page.mouse.up()
        wait_until(lambda: np.linalg.norm(a.snap.push) == 0.0, timeout=30, what="released")
    finally:
        tap.close()
    ds_a, ds_b = a.snap.s - a_s0, b.snap.s - b_s0
    assert abs(ds_a) > 0.002, f"Ann's tangential push moved s by only {ds_a:.5f} ({tried})"
    assert abs(ds_b) < 0.1 * abs(ds_a), f"Bob's robot moved too (ds {ds_b:.5f})"
    print(f"two robots: grabs tried before {tried}; Ann ds {ds_a:.4f}, Bob ds {ds_b:.2e}")


def test_teacher_preset_reaches_both(classroom: ClassroomApp, pages: dict) -> None:
    pages["teacher"].get_by_role("button", name="FM for all", exact=True).click()
    for name in ("Ann", "Bob"):
        st = state(classroom, name)
        box = pages[name].get_by_label("f_th [N]")

        def fm_in_session(st: Any = st) -> bool:
            return bool(st.settings["admittance.f_th"] == 1e4)

        def fm_on_page(box: Any = box) -> bool:
            return float(box.input_value()) == 1e4

        wait_until(fm_in_session, what=f"{name} FM")
        wait_until(fm_on_page, what=f"{name}'s widget")


def test_locked_student_cannot_change_f_v(classroom: ClassroomApp, pages: dict) -> None:
    teacher = pages["teacher"]
    teacher.get_by_label("Lock student settings").check()
    wait_until(lambda: classroom.locked, what="locked")
    box = pages["Bob"].get_by_label("f_v [N]")
    wait_until(box.is_disabled, what="f_v disabled on Bob's page")
    before = state(classroom, "Bob").settings["admittance.f_v"]
    from playwright.sync_api import Error

    try:  # a disabled widget sends nothing; try typing anyway
        box.fill("5", force=True, timeout=5_000)
        box.press("Enter", timeout=5_000)
    except Error:
        pass
    time.sleep(2.0)
    assert state(classroom, "Bob").settings["admittance.f_v"] == before
    teacher.get_by_label("Lock student settings").uncheck()
    wait_until(lambda: not classroom.locked, what="unlocked")


def test_teacher_shows_one_robot_on_every_page(classroom: ClassroomApp, pages: dict) -> None:
    teacher, bob = pages["teacher"], pages["Bob"]
    teacher.get_by_label("student", exact=True).click()
    teacher.get_by_role("option", name="Ann", exact=True).click()
    teacher.get_by_role("button", name="Show on every page", exact=True).click()
    wait_until(lambda: classroom.shown == sid(classroom, "Ann"), what="shown")
    wait_until(lambda: "shown by the teacher" in bob.inner_text("body"), what="Bob sees it")
    assert "Ann" in bob.inner_text("body")
    assert page_of(classroom, "Bob").scene.gizmo is None  # read-only: no gizmo
    teacher.get_by_role("button", name="Back to own robots", exact=True).click()
    wait_until(lambda: "shown by the teacher" not in bob.inner_text("body"), what="back")
    wait_until(lambda: page_of(classroom, "Bob").scene.gizmo is not None, what="gizmo back")


def test_a_student_records_and_downloads_her_own(
    classroom: ClassroomApp, pages: dict, tmp_path: Any
) -> None:
    """Ann records on her page (Record, Stop recording, Download session): the file the
    browser saves is her session (her name, the s her robot restarted at), not Bob's."""
    from app.session import load_session

    page, st, bob = pages["Ann"], state(classroom, "Ann"), state(classroom, "Bob")
    page.get_by_text("Recording", exact=True).click()
    page.get_by_role("button", name="Record", exact=True).click()
    wait_until(lambda: st.settings.get("recording") is not None, what="Ann recording")
    s0 = st.settings["recording"]
    assert bob.settings.get("recording") is None
    time.sleep(1.5)
    page.get_by_role("button", name="Stop recording").click()
    download = page.get_by_role("button", name="Download session")
    wait_until(lambda: not download.is_disabled(), what="Download session enabled")
    assert bob.settings.get("recorded") is None
    download.click()
    with page.expect_download(timeout=60_000) as info:
        page.get_by_text("ann.json").first.click()  # the link in Viser's download notification
    file = tmp_path / "ann.json"
    info.value.save_as(file)
    session = load_session(file)
    assert session.name == "Ann" and session.s0 == s0 and session.ticks > 500
    assert st.settings["recorded"][1:] == ("Ann", session.duration_s, len(session.events))
