"""The classroom server with light websocket clients: join codes, one robot per student,
the teacher's lock and presets, refusals, and a session ended after its grace time."""

from __future__ import annotations

import asyncio
import contextlib
import time
import urllib.error
import urllib.request

import numpy as np
import pytest
import websockets

from app.classroom.app import ClassroomApp
from app.classroom.clients import ClassClient
from app.classroom.gate import Codes, Gate, check_code, make_code
from app.classroom.roster import JoinError, clean_name
from app.web.bench_serve import _free_port
from app.web.faults import wait_for

STUDENT, TEACHER = "stud-code-1", "teach-code-1"
GRACE_S = 2.0


@pytest.fixture(scope="module")
def app(tmp_path_factory: pytest.TempPathFactory):  # type: ignore[no-untyped-def]
    data = tmp_path_factory.mktemp("data") / "paths"
    with contextlib.redirect_stdout(None):
        a = ClassroomApp(
            student_code=STUDENT,
            teacher_code=TEACHER,
            port=_free_port(),
            workers=1,
            grace_s=GRACE_S,
            max_students=6,
            data_dir=str(data),
        ).start()
    yield a
    a.stop()


def run(coro):  # type: ignore[no-untyped-def]
    return asyncio.run(coro)


def get(url: str) -> tuple[int, str, list[str]]:
    try:
        with urllib.request.urlopen(url, timeout=10) as r:
            return r.status, r.read(2000).decode(errors="replace"), r.headers.get_all("Set-Cookie")
    except urllib.error.HTTPError as e:
        return e.code, e.read().decode(), []


async def student(app: ClassroomApp, name: str) -> ClassClient:
    c = ClassClient(app.port, STUDENT, f"seat-{name.lower():a<20}")
    await c.open(robot=False)
    await c.join(name, timeout=60.0)
    return c


def session(app: ClassroomApp, c: ClassClient):  # type: ignore[no-untyped-def]
    assert c.seat is not None
    return app.hub.sessions[c.seat]


def test_codes_and_names() -> None:
    assert len(make_code()) == 8 and make_code() != make_code()
    for bad in ("abc", "a b c d", "x" * 65, "ä-code"):
        with pytest.raises(ValueError):
            check_code(bad, "--student-code")
    gate = Gate(Codes({"student": "s-1234", "teacher": "t-1234"}), log=lambda line: None)
    assert gate.codes.role_of("t-1234") == "teacher" and gate.codes.role_of("s-12345") is None
    assert clean_name("  Ann\n\t<script>Lee  ") == "Ann scriptLee"
    with pytest.raises(JoinError):
        clean_name("<>/")


def test_page_and_websocket_need_a_code(app: ClassroomApp) -> None:
    base = f"http://127.0.0.1:{app.port}"
    status, body, _ = get(base + "/")
    assert status == 403 and "needs a join code" in body and "viser" not in body.lower()
    status, body, _ = get(base + "/?code=wrong-code")
    assert status == 403 and "not valid" in body
    assert "wrong-code" not in "\n".join(app.refusals)  # a code is never logged
    status, body, cookies = get(base + f"/?code={STUDENT}")
    assert status == 200 and any(c.startswith("guidesim_code=") for c in cookies)
    assert any(c.startswith("guidesim_seat=") for c in cookies)

    async def main() -> None:
        for code in (None, "wrong-code"):
            c = ClassClient(app.port, code)
            with pytest.raises(websockets.InvalidStatus) as exc:
                await c.open(robot=False)
            assert exc.value.response.status_code == 403

    run(main())


def test_each_student_has_own_robot_and_teacher_leads(app: ClassroomApp) -> None:
    async def main() -> None:
        a, b = await student(app, "Ann"), await student(app, "Bob")
        teacher = ClassClient(app.port, TEACHER, "seat-teacher-aaaaaaaaaa")
        await teacher.open(robot=False)
        assert session(app, a) is not session(app, b)
        # A push on Ann's page pushes Ann's robot only.
        tcp = session(app, a).snap.tcp
        await a.drag_start()
        for k in range(10):
            await a.drag_to(tuple(tcp + np.array([0.0, 0.0, 0.01 * k])))
            await asyncio.sleep(0.05)
        assert await wait_for(lambda: session(app, a).pushing, 5.0) is not None
        assert np.linalg.norm(session(app, a).snap.push) > 1.0
        assert not session(app, b).pushing and np.linalg.norm(session(app, b).snap.push) == 0
        await a.drag_end()
        # Ann's f_v is hers alone.
        await a.set_value("f_v [N]", 12.0)
        fv = "admittance.f_v"
        assert await wait_for(lambda: session(app, a).settings[fv] == 12.0, 5.0) is not None
        assert session(app, b).settings[fv] == 40.0
        # The teacher's FAM preset reaches both.
        await wait_for(lambda: "FAM for all" in teacher.uuid_of, 10.0)
        await teacher.click("FAM for all")
        both = lambda: all(session(app, c).settings[fv] == 0.0 for c in (a, b))  # noqa: E731
        assert await wait_for(both, 5.0) is not None
        # Locked: a student's f_v is refused and nothing changes; reset still works.
        await teacher.set_value("Lock student settings", True)
        assert await wait_for(lambda: app.locked, 5.0) is not None
        n = len(b.notifications)
        await b.set_value("f_v [N]", 33.0)
        assert await wait_for(lambda: len(b.notifications) > n, 5.0) is not None
        assert "locked" in str(b.notifications[-1])
        await asyncio.sleep(0.3)
        assert session(app, b).settings[fv] == 0.0
        await b.click("Reset to path start")
        assert await wait_for(lambda: session(app, b).snap.s < 0.01, 5.0) is not None
        await teacher.set_value("Lock student settings", False)
        # The teacher sends a library path to all: both robots move onto it.
        before = {c.seat: session(app, c).settings["path"] for c in (a, b)}
        await teacher.set_value("library path", "paper-line")
        await asyncio.sleep(0.3)
        await teacher.click("Send path to all")

        def on_new_path() -> bool:
            return all(session(app, c).settings["path"][0] > before[c.seat][0] for c in (a, b))

        assert await wait_for(on_new_path, 10.0) is not None
        for c in (a, b):
            assert type(session(app, c).settings["path"][1]) is not type(before[c.seat][1])
        # A teacher's control sent from a student page is refused and logged.
        n = len(app.refusals)
        await b.send(
            {
                "type": "GuiUpdateMessage",
                "uuid": teacher.uuid("Pause all"),
                "updates": {"value": True},
            }
        )
        assert await wait_for(lambda: len(app.refusals) > n, 5.0) is not None
        assert "teacher-only" in app.refusals[-1] and "Bob" in app.refusals[-1]
        await asyncio.sleep(0.3)
        assert session(app, a).snap.playing and session(app, b).snap.playing
        for c in (a, b, teacher):
            await c.close()

    run(main())


def test_one_students_divergence_touches_no_one_else(app: ClassroomApp) -> None:
    async def main() -> None:
        a, b = await student(app, "Cem"), await student(app, "Dee")
        s_b = session(app, b).snap.s
        # A simulation that raises inside its tick (as a NaN deep in the controller would):
        # the worker restarts that session at rest; the other keeps running.
        app.hub.command(str(a.seat), _Explode())
        assert await wait_for(lambda: a.notifications, 10.0) is not None
        assert "diverged" in str(a.notifications[-1]) or "reset" in str(a.notifications[-1])
        await asyncio.sleep(1.0)
        assert session(app, b).snap.playing and session(app, b).snap.s > s_b
        assert not b.notifications
        for c in (a, b):
            await c.close()

    run(main())


class _Explode:
    """A feature command whose apply_to raises (a stand-in for a bug in a plug-in)."""

    client_id = None

    def apply_to(self, engine) -> None:  # type: ignore[no-untyped-def]
        raise RuntimeError("boom")


def test_session_ends_after_grace_and_frees_memory(app: ClassroomApp) -> None:
    async def main() -> tuple[float, float, float]:
        warm = await student(app, "Warm")  # the first session loads code and models once
        await warm.close()
        await wait_for(lambda: warm.seat not in app.hub.sessions, GRACE_S + 10.0, poll=0.1)
        await asyncio.sleep(0.5)
        rss0 = app.hub.worker_rss_mb()[0]
        clients = [await student(app, f"Eve{i}") for i in range(3)]
        seats = [str(c.seat) for c in clients]
        await asyncio.sleep(1.0)
        rss1 = app.hub.worker_rss_mb()[0]
        # A reload within the grace time comes back to the same robot.
        await clients[0].close()
        again = ClassClient(app.port, STUDENT, seats[0])
        await again.open(timeout=20.0)
        back = app.roster.get(seats[0])
        assert seats[0] in app.hub.sessions and back is not None and back.name == "Eve0"
        await again.close()
        for c in clients[1:]:
            await c.close()
        gone = lambda: all(s not in app.hub.sessions for s in seats)  # noqa: E731
        assert await wait_for(gone, GRACE_S + 10.0, poll=0.1) is not None
        assert all(app.roster.get(s) is None for s in seats)
        await asyncio.sleep(1.0)
        rss2 = app.hub.worker_rss_mb()[0]
        return rss0, rss1, rss2

    rss0, rss1, rss2 = run(main())
    grew = rss1 - rss0
    # Each session holds a MuJoCo model and data, the Pinocchio model and the histories.
    assert grew > 3.0, (rss0, rss1, rss2)
    assert rss2 - rss0 < 0.5 * grew, f"memory not returned: {rss0:.1f} → {rss1:.1f} → {rss2:.1f}"


def test_a_student_cannot_join_a_full_class_or_twice_by_name(app: ClassroomApp) -> None:
    async def main() -> None:
        a = await student(app, "Fay")
        dup = ClassClient(app.port, STUDENT, "seat-other-fay-aaaaaaaa")
        await dup.open(robot=False)
        await wait_for(lambda: "Join" in dup.uuid_of, 10.0)
        await dup.set_value("your name", "fay")
        await asyncio.sleep(0.3)
        await dup.click("Join")
        page = next(p for p in app.pages.values() if p.sid == dup.seat)

        def taken() -> bool:  # the note under the join form (a markdown, on the server)
            return page.join is not None and "taken" in page.join[3].content

        assert await wait_for(taken, 10.0) is not None
        assert "seat-other-fay-aaaaaaaa" not in app.hub.sessions
        for c in (a, dup):
            await c.close()

    run(main())
    time.sleep(0.1)


def _csv_rows(data: bytes) -> dict[str, np.ndarray]:
    import io

    table = np.genfromtxt(io.BytesIO(data), delimiter=",", names=True)
    return {n: np.asarray(table[n]) for n in table.dtype.names or ()}


async def _download(c: ClassClient, label: str, suffix: str, timeout: float = 60.0) -> bytes:
    n = len(c.downloads)
    await c.click(label)
    got = lambda: any(name.endswith(suffix) for name, _ in c.downloads[n:])  # noqa: E731
    assert await wait_for(got, timeout, poll=0.05) is not None, f"no {suffix} for {label!r}"
    return next(data for name, data in c.downloads[n:] if name.endswith(suffix))


def test_each_student_records_and_downloads_only_their_own(app: ClassroomApp) -> None:
    """Two students record at once; one pushes along her path, the other does not. Each
    page's downloads (session file and trajectory CSV) hold that student's robot alone:
    the pusher's rows carry her push and an s that moved, ending where her live robot
    stands; the other's rows carry no force and an s that stayed at his robot's. The
    teacher can download either student's recording; an empty one is refused."""
    from app.session import parse_session
    from app.web import commands as cmd
    from app.web.recording_controls import csv_file
    from app.web.snapshot import hand_point

    async def main() -> None:
        g, h = await student(app, "Gus"), await student(app, "Hal")
        teacher = ClassClient(app.port, TEACHER, "seat-teacher-bbbbbbbbbb")
        await teacher.open(robot=False)
        sg, sh = str(g.seat), str(h.seat)
        # Nothing recorded yet: a download is refused on the page that asked.
        n = len(h.notifications)
        await h.click("Download session")
        assert await wait_for(lambda: len(h.notifications) > n, 10.0) is not None
        assert "nothing recorded" in str(h.notifications[-1])
        # FAM (f_v = 0): only a push moves a robot.
        for s_ in (sg, sh):
            app.hub.command(s_, cmd.SetSettings({"admittance.f_v": 0.0}))
        snaps = lambda: [app.hub.sessions[s_].snap for s_ in (sg, sh)]  # noqa: E731
        at_rest = lambda: all(s is not None and abs(s.v) < 1e-5 for s in snaps())  # noqa: E731
        assert await wait_for(at_rest, 20.0, poll=0.05) is not None
        for c in (g, h):
            await c.click("Record")
        recording = lambda: all(  # noqa: E731
            app.hub.sessions[s_].settings.get("recording") is not None for s_ in (sg, sh)
        )
        assert await wait_for(recording, 10.0) is not None

        # The teacher's class table says who is recording.
        def row(n: str) -> str:
            tables = [m for m in teacher.markdown.values() if f"| {n} |" in m]
            lines = tables[-1].splitlines() if tables else []
            return next((x for x in lines if x.startswith(f"| {n} |")), "")

        shows = lambda: all("(recording)" in row(n) for n in ("Gus", "Hal"))  # noqa: E731
        assert await wait_for(shows, 10.0) is not None, (row("Gus"), row("Hal"))
        await asyncio.sleep(0.5)
        # Gus pushes along his path's tangent for a second; Hal does not.
        snap = session(app, g).snap
        hp, t = hand_point(snap), snap.R_tnb[:, 0]
        await g.drag_start()
        for k in range(1, 11):
            await g.drag_to(tuple(hp + 0.005 * k * t))
            await asyncio.sleep(0.1)
        await asyncio.sleep(1.0)
        await g.drag_end()
        assert await wait_for(at_rest, 20.0, poll=0.05) is not None
        for c in (g, h):
            await c.click("Stop recording")
        stopped = lambda: all(  # noqa: E731
            app.hub.sessions[s_].settings.get("recording") is None
            and app.hub.sessions[s_].settings.get("recorded") is not None
            for s_ in (sg, sh)
        )
        assert await wait_for(stopped, 10.0) is not None
        live_s = dict(zip((sg, sh), [s.s for s in snaps() if s is not None], strict=True))
        files = {}
        for c in (g, h):
            sess = parse_session(await _download(c, "Download session", ".json"))
            csv = await _download(c, "Download trajectory CSV", "-trajectory.csv")
            # Made by `guidesim run` in a child process: the single-robot server's file.
            assert csv == csv_file(sess)[1]
            files[str(c.seat)] = (sess, _csv_rows(csv))
        # Each page got its own two files, named after its student, and nothing else.
        assert [n for n, _ in g.downloads] == ["gus.json", "gus-trajectory.csv"]
        assert [n for n, _ in h.downloads] == ["hal.json", "hal-trajectory.csv"]
        for seat, pushed in ((sg, True), (sh, False)):
            sess, rows = files[seat]
            dt = sess.dt
            assert len(rows["t"]) == sess.ticks > 1000  # the whole recording, every tick
            assert np.allclose(np.diff(rows["t"]), dt, rtol=0, atol=1e-9), "rows one tick apart"
            push = np.linalg.norm(np.column_stack([rows["hx"], rows["hy"], rows["hz"]]), axis=1)
            ds = float(rows["s"].max() - rows["s"].min())
            # The replayed rows end where the live robot (the worker's snapshot) stands.
            assert abs(rows["s"][-1] - live_s[seat]) < 1e-4, (rows["s"][-1], live_s[seat])
            if pushed:
                assert push.max() > 5.0 and ds > 0.002, (push.max(), ds)
                assert any(k.startswith("browser-") for k in sess.clients)
            else:
                assert push.max() == 0.0 and ds < 1e-5, (push.max(), ds)
                assert not sess.clients
        assert abs(live_s[sg] - live_s[sh]) > 1e-3  # two robots, two traces
        # The teacher downloads Gus's session: the same file Gus got.
        await wait_for(lambda: "Download their session" in teacher.uuid_of, 10.0)
        await teacher.set_value("student", "Gus")
        await asyncio.sleep(0.3)
        data = await _download(teacher, "Download their session", ".json")
        assert data == g.downloads[0][1]
        for c in (g, h, teacher):
            await c.close()

    run(main())


def test_shadows_are_each_pages_own(app: ClassroomApp) -> None:
    """A page's View > Shadows box switches the default lights' shadows on that page only:
    the page that unticks it is sent lights without shadows; the other page is sent nothing."""

    async def main() -> None:
        i, j = await student(app, "Ivy"), await student(app, "Jon")
        assert await wait_for(lambda: bool(i.shadows) and bool(j.shadows), 10.0) is not None
        assert i.shadows[-1] is True and j.shadows[-1] is True  # as the class started
        n_j = len(j.shadows)
        await i.set_value("Shadows", False)
        assert await wait_for(lambda: i.shadows[-1] is False, 5.0) is not None
        await asyncio.sleep(0.5)  # a dozen publisher frames
        assert len(j.shadows) == n_j, "the other page was sent lights too"
        for c in (i, j):
            await c.close()

    run(main())
