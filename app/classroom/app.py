"""``guidesim serve --classroom``: one Viser server, a robot per student, a teacher who leads.

Threads and processes: Viser's event loop runs the callbacks, which only check and forward
commands to the :class:`~app.classroom.hub.Hub`; the worker processes step the simulations;
one publisher thread (:meth:`ClassroomApp._publish`) sends every page its scene at
``refresh_hz`` and the class table a few times a second. The rules enforced here:

- a page's role comes from its join code (:mod:`app.classroom.gate`): student or teacher;
- a student's commands go only to that student's session, and only the student kinds
  (play, pause, reset, push, f_v/f_th, the presets, record and download); while the
  teacher has locked the settings only push, reset and the recording pass; while the
  teacher shows one robot to all, the pages are read-only views of it;
- a teacher-only action from a student connection is refused and logged;
- a recording (:mod:`app.classroom.recording`) is made in the student's session and sent
  only to that student's page or to the teacher.
"""

from __future__ import annotations

import queue
import sys
import threading
from dataclasses import dataclass
from typing import Any

import viser

from app.classroom.gate import Codes, Gate, connection_info, gated_server
from app.classroom.hub import Hub
from app.classroom.recording import FetchRecording, RecordingFile, deliver
from app.classroom.roster import DEFAULT_GRACE_S, DEFAULT_MAX_STUDENTS, JoinError, Roster
from app.classroom.teacher import TeacherPanel
from app.classroom.views import RobotScene, StudentPanel, status_line
from app.web import commands as cmd
from app.web.gui import PRESETS
from app.web.recording_panel import StartRecording, StopRecording

RECORDING = (StartRecording, StopRecording, FetchRecording)  # allowed while locked too
STUDENT_KINDS = (cmd.Play, cmd.Pause, cmd.Reset, cmd.HandGrab, cmd.HandMove, cmd.HandRelease,
                 *RECORDING)  # fmt: skip
LOCKED_KINDS = (cmd.Reset, cmd.HandGrab, cmd.HandMove, cmd.HandRelease, *RECORDING)
HANDS = (cmd.HandGrab, cmd.HandMove, cmd.HandRelease)
STUDENT_SETTINGS = frozenset({"admittance.f_v", "admittance.f_th"})
TABLE_EVERY = 10  # class table and status lines every 10th refresh


@dataclass
class Page:
    client: viser.ClientHandle
    role: str  # "student" or "teacher"
    sid: str | None = None  # the student's session (None: not joined yet / teacher)
    scene: RobotScene | None = None
    panel: Any = None
    join: Any = None  # the join widgets, until joined


class ClassroomApp:
    def __init__(
        self,
        *,
        student_code: str,
        teacher_code: str,
        host: str = "127.0.0.1",
        port: int = 8080,
        max_students: int = DEFAULT_MAX_STUDENTS,
        grace_s: float = DEFAULT_GRACE_S,
        workers: int | None = None,
        refresh_hz: float = 25.0,
        scenario: str = "helix-cvf",
        data_dir: str | None = None,
        shadows: bool = True,
    ) -> None:
        from app.library import MAX_UPLOAD_BYTES, PathLibrary, default_data_dir
        from app.plant import Plant
        from app.web import guard

        self.refusals: list[str] = []  # refused actions (also printed to stderr)
        self.gate = Gate(Codes({"student": student_code, "teacher": teacher_code}), self._log)
        self.scenario = scenario
        self.shadows = bool(shadows)  # how each page starts (its View folder switches them)
        self.refresh_hz = float(refresh_hz)
        self.locked = False
        self.shown: str | None = None  # the session every page shows, or None
        self.roster = Roster(max_students, grace_s)
        self.library = PathLibrary(data_dir or default_data_dir())
        self.model = Plant().model
        self._events: queue.SimpleQueue[tuple[str, list[Any]]] = queue.SimpleQueue()
        self.hub = Hub(workers, refresh_hz, on_events=lambda sid, ev: self._events.put((sid, ev)))
        self.pages: dict[int, Page] = {}
        self._pages_lock = threading.Lock()
        self._watched: dict[str, bool] = {}
        self.teacher_uuids: set[str] = set()  # the teacher panels' widgets
        self.frames = 0
        with gated_server(self.gate):
            self.server = viser.ViserServer(host=host, port=port, verbose=False)
        scene = self.server.scene
        scene.set_up_direction("+z")
        scene.configure_environment_map(None)
        scene.add_light_hemisphere("/light/sky", intensity=1.5)
        scene.add_light_directional("/light/sun", intensity=2.0, position=(1.0, -1.0, 2.0))
        scene.add_grid("/floor", width=2.0, height=2.0, cell_size=0.1)
        self.server.gui.configure_theme(control_width="large")
        guard.install(self.server, MAX_UPLOAD_BYTES)
        self._guard_client = lambda c: guard.install_client(self.server, c)
        self.server.on_client_connect(self._connect)
        self.server.on_client_disconnect(self._disconnect)
        self._stop = threading.Event()
        self._publisher = threading.Thread(target=self._publish, name="classroom-pub", daemon=True)

    # -- life cycle ----------------------------------------------------------------------
    @property
    def port(self) -> int:
        return int(self.server.get_port())

    def urls(self, host: str | None = None) -> dict[str, str]:
        h = host or self.server.get_host()
        h = "localhost" if h in ("127.0.0.1", "::1") else h
        codes = self.gate.codes.by_role
        return {r: f"http://{h}:{self.port}/?code={c}" for r, c in codes.items()}

    def start(self) -> ClassroomApp:
        self._publisher.start()
        return self

    def stop(self) -> None:
        self._stop.set()
        self._publisher.join(2.0)
        self.server.stop()
        self.hub.stop()

    def _log(self, line: str) -> None:
        self.refusals.append(line)
        print(line, file=sys.stderr, flush=True)

    # -- connections ---------------------------------------------------------------------
    def _connect(self, client: viser.ClientHandle) -> None:
        try:
            self._connect_page(client)
        except Exception as exc:  # one page's failure must not stop the server
            import traceback

            traceback.print_exc()
            self._log(f"guidesim: classroom: page {client.client_id}: {type(exc).__name__}: {exc}")

    def _connect_page(self, client: viser.ClientHandle) -> None:
        role, seat = connection_info(self.server, self.gate, client.client_id)
        if role is None:  # cannot happen past the gate; never show anything
            client.add_notification("Refused", "no valid join code", color="red")
            return
        page = Page(client, role)
        with self._pages_lock:
            self.pages[client.client_id] = page
        if role == "teacher":
            page.scene = RobotScene(client, self.model, None)
            page.panel = TeacherPanel(client, self, self.shadows)
            self.teacher_uuids.update(h._impl.uuid for h in page.panel.handles)
        else:
            self._watch_for_teacher_controls(client)
            page.sid = seat or f"conn-{client.client_id}"
            if self.roster.get(page.sid) is not None:  # a reload: back to the same robot
                self._joined(page)
            else:
                self._join_form(page)
        self._guard_client(client)

    def _watch_for_teacher_controls(self, client: viser.ClientHandle) -> None:
        """Viser routes a page's GUI messages to its own widgets only, so a student page
        cannot reach the teacher's; one that sends a teacher control's id is logged."""
        from viser import _messages

        def check(client_id: int, message: Any) -> None:
            if getattr(message, "uuid", None) in self.teacher_uuids:
                self._refuse(client_id, "teacher-only action from a student page")

        client._websock_connection.register_handler(_messages.GuiUpdateMessage, check)

    def _disconnect(self, client: viser.ClientHandle) -> None:
        with self._pages_lock:
            page = self.pages.pop(client.client_id, None)
        if page is not None and page.sid is not None:
            self.hub.command(page.sid, cmd.HandRelease(client.client_id))
            self.roster.detach(client.client_id)

    def _join_form(self, page: Page) -> None:
        gui = page.client.gui
        intro = gui.add_markdown("**Welcome.** Type your name and press *Join* to get your robot.")
        name = gui.add_text("your name", initial_value="")
        button = gui.add_button("Join")
        note = gui.add_markdown("")
        page.join = (intro, name, button, note)

        def join(e: viser.GuiEvent) -> None:
            assert page.sid is not None
            try:
                self.enrol(page.sid, name.value)
            except JoinError as exc:
                note.content = f"⛔ {exc}"
                return
            for h in page.join:
                h.remove()
            page.join = None
            self._joined(page)
            self._guard_client(page.client)

        button.on_click(join)

    def enrol(self, sid: str, name: object) -> None:
        """Join student ``name`` on seat ``sid`` and start its session (JoinError if not)."""
        student = self.roster.join(sid, name)
        if student.sid not in self.hub.sessions:
            self.hub.open(student.sid, self.scenario)

    def _joined(self, page: Page) -> None:
        assert page.sid is not None
        sid = page.sid
        self.roster.attach(sid, page.client.client_id)
        page.scene = RobotScene(page.client, self.model, lambda c: self.student_put(sid, c))
        student = self.roster.get(sid)
        page.panel = StudentPanel(
            page.client,
            lambda c: self.student_put(sid, c),
            student.name if student is not None else "session",
            self.shadows,
        )
        page.panel.set_locked(self.locked)
        st = self.hub.sessions.get(sid)
        if st is not None and st.settings:
            page.panel.show_settings(st.settings)

    # -- the rules -----------------------------------------------------------------------
    def _page_of(self, client_id: int | None) -> Page | None:
        return self.pages.get(client_id) if client_id is not None else None

    def _refuse(self, client_id: int | None, text: str) -> None:
        page = self._page_of(client_id)
        who = "?"
        if page is not None:
            st = self.roster.get(page.sid) if page.sid else None
            who = f"{page.role} {st.name if st else ''}".strip()
            page.client.add_notification("Refused", text, auto_close_seconds=6.0, color="red")
        self._log(f"guidesim: classroom: refused from {who} (client {client_id}): {text}")

    def student_put(self, sid: str, c: Any) -> None:
        """A command from a student page of session ``sid``: checked, then to its session."""
        client_id = getattr(c, "client_id", None)
        page = self._page_of(client_id)
        if page is not None and page.sid != sid:  # cannot happen through the widgets
            self._refuse(client_id, "a command for another student's robot")
            return
        if self.shown is not None and self.shown != sid and not isinstance(c, FetchRecording):
            if not isinstance(c, HANDS):
                self._refuse(client_id, "the teacher is showing one robot to everyone")
            return
        if isinstance(c, cmd.SetSettings) and self.locked:
            self._refuse(client_id, "the teacher has locked the settings (push and reset only)")
            self._resync(sid)
            return
        if isinstance(c, cmd.SetSettings):
            bad = set(c.values) - STUDENT_SETTINGS
            if bad:
                self._refuse(client_id, f"students may not change {sorted(bad)}")
                return
        elif self.locked and not isinstance(c, LOCKED_KINDS):
            self._refuse(client_id, "the teacher has locked the settings (push and reset only)")
            return
        elif not isinstance(c, STUDENT_KINDS):
            self._refuse(client_id, f"{type(c).__name__} is not a student action")
            return
        self.hub.command(sid, c)

    def teacher_only(self, event: viser.GuiEvent, action: str) -> bool:
        page = self._page_of(event.client_id)
        if page is None or page.role != "teacher":
            self._refuse(event.client_id, f"teacher-only action {action!r}")
            return False
        return True

    def _resync(self, sid: str) -> None:
        st = self.hub.sessions.get(sid)
        for page in list(self.pages.values()):
            if page.sid == sid and isinstance(page.panel, StudentPanel) and st is not None:
                page.panel.show_settings(st.settings)

    # -- teacher actions -----------------------------------------------------------------
    def _all_sids(self) -> list[str]:
        return [s.sid for s in self.roster.students() if s.sid in self.hub.sessions]

    def preset_all(self, name: str) -> None:
        for sid in self._all_sids():
            self.hub.command(sid, cmd.SetSettings(dict(PRESETS[name])))

    def pause_all(self, pause: bool) -> None:
        for sid in self._all_sids():
            self.hub.command(sid, cmd.Pause() if pause else cmd.Play())

    def set_locked(self, locked: bool) -> None:
        self.locked = bool(locked)
        for page in list(self.pages.values()):
            if isinstance(page.panel, StudentPanel):
                page.panel.set_locked(self.locked)

    def path_names(self) -> list[str]:
        return [e.name for e in self.library.list() if e.valid]

    def path_all(self, name: str) -> None:
        from app.web.designer import ApplyPath

        try:
            path = self.library.load(name)
        except Exception as exc:
            self._log(f"guidesim: classroom: path {name!r}: {exc}")
            return
        for sid in self._all_sids():
            self.hub.command(sid, ApplyPath(path))

    def show(self, sid: str | None) -> None:
        self.shown = sid if sid in self.hub.sessions else None

    def fetch_recording(self, sid: str | None, client_id: int, what: str) -> bool:
        """The teacher asks student ``sid``'s last recording (False: no such student)."""
        if sid is None or sid not in self.hub.sessions:
            return False
        self.hub.command(sid, FetchRecording(client_id, what))
        return True

    def _deliver(self, sid: str, file: RecordingFile) -> None:
        """A recording's file from session ``sid``'s worker: to the page that asked, if that
        page is the student's own or the teacher's (else refused and logged)."""
        page = self._page_of(file.client_id)
        if page is None or page.panel is None:
            return  # the page closed (or reloaded) meanwhile
        if page.role != "teacher" and page.sid != sid:
            self._refuse(file.client_id, "another student's recording")
            return
        say = page.panel.say_recording
        deliver(file, page.client, say)

    def sid_of_name(self, name: str) -> str | None:
        for s in self.roster.students():
            if s.name == name:
                return s.sid
        return None

    # -- publisher -----------------------------------------------------------------------
    def _shows(self, page: Page) -> str | None:
        if self.shown is not None:
            return self.shown
        if page.role == "teacher":
            sel = page.panel.selected() if page.panel is not None else None
            return sel or next(iter(self._all_sids()), None)
        return page.sid

    def _publish(self) -> None:
        from app.web.pacer import run_paced

        run_paced(self._stop, 1.0 / self.refresh_hz, self._publish_once, "classroom publisher")

    def _publish_once(self) -> None:
        for student in self.roster.expired():
            self.hub.close(student.sid)
            if self.shown == student.sid:
                self.shown = None
        self._handle_events()
        pages = list(self.pages.values())
        watched = {s.sid: bool(s.clients) for s in self.roster.students()}
        table = self.frames % TABLE_EVERY == 0
        for page in pages:
            sid = self._shows(page)
            if sid is not None:
                watched[sid] = True
            st = self.hub.sessions.get(sid) if sid is not None else None
            if page.scene is None or st is None or st.snap is None:
                continue
            try:
                if page.panel is not None:
                    page.panel.shadows.apply()
                if page.role == "student":
                    page.scene.set_pushable(sid == page.sid, st.snap.tcp)
                path = st.settings.get("path")
                page.scene.update(st.snap, ((sid, path[0]), path[1]) if path else None)
                if table:
                    self._status(page, sid, st)
            except Exception as exc:  # a page that just closed
                if page.client.client_id in self.pages:
                    raise exc
        for sid, w in watched.items():
            if self._watched.get(sid) != w:
                self._watched[sid] = w
                self.hub.watch(sid, w)
        self.frames += 1

    def _status(self, page: Page, sid: str | None, st: Any) -> None:
        student = self.roster.get(sid) if sid else None
        name = student.name if student else "?"
        if isinstance(page.panel, StudentPanel):
            extra = " · 👀 shown by the teacher" if self.shown is not None else ""
            page.panel.status.content = status_line(name, st.snap, extra)
            page.panel.recording.show(st.settings)
        elif isinstance(page.panel, TeacherPanel):
            rows = []
            for s in self.roster.students():
                sst = self.hub.sessions.get(s.sid)
                note = "" if s.clients else "(left)"
                if sst is not None and sst.lost:
                    note = "(lost)"
                if self.shown == s.sid:
                    note += " (shown)"
                if sst is not None and sst.settings.get("recording") is not None:
                    note += " (recording)"
                rows.append((s.name, sst.snap if sst else None, bool(sst and sst.pushing), note))
            page.panel.refresh(rows, [s.name for s in self.roster.students()])
            page.panel.message.content = status_line(f"viewing {name}", st.snap)

    def _handle_events(self) -> None:
        while True:
            try:
                sid, events = self._events.get_nowait()
            except queue.Empty:
                return
            for ev in events:
                if isinstance(ev, cmd.Refused):
                    self._refuse(ev.client_id, ev.message)
                    self._resync(sid)
                elif isinstance(ev, RecordingFile):
                    self._deliver(sid, ev)
                elif isinstance(ev, cmd.Alert):
                    for page in list(self.pages.values()):
                        if page.sid == sid:
                            page.client.add_notification("Simulation reset", ev.message)
                else:
                    self._resync(sid)
