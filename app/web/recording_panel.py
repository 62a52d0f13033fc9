"""The "Recording" folder: record a live session, save / download it, replay it in the
browser with a time scrubber.

Record restarts the simulation at rest at its current s (:meth:`SessionRecording.start`:
the start of a replay must be reproducible) — the panel says so. While recording, every
input the sim thread applies (summed pushes, parameter changes, the inner loop, restarts,
path approaches) goes into ``sim.input_log``; each browser's spring force is noted as
metadata when it changes (:meth:`LiveRecording.note_hands`). Stop gives a
:class:`~app.session.Session`; then

- "Download trajectory CSV" replays it (bit-identical rows) in a worker thread and sends
  ``trajectory.csv``;
- "Download video" renders it as MP4 (``guidesim render`` in a child process at low CPU
  priority, :mod:`app.render.job`; a worker thread waits and shows the progress) and sends
  ``<name>.mp4``;
- "Save session" writes ``<sessions dir>/<name>-<time>.json`` where the sessions dir is the
  data dir's sibling ``sessions/`` (``~/.local/share/guidesim/sessions`` by default);
  "Download session" sends the same JSON to the browser.

Replay: pick a saved session (or the last recording), "Load for replay" replays it in a
worker thread, then the "replay time" slider shows that instant: the engine pauses the live
sim and publishes a snapshot built from the frame (plant qpos → body poses by MuJoCo
kinematics on a private ``MjData``, r_d, TNB, forces), so the scene and arrows update the
same way as live; a text line gives s, mode, v, c and the forces. "Back to live" resumes.

A rebuild of the simulation while recording (realism change, scenario load, divergence)
ends what the recording sees at that tick; Stop still gives a valid session up to there.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path as FsPath
from typing import Any

import mujoco
import numpy as np

from app.human_replay import HumanLog
from app.recorder import INDEX
from app.session import (
    Session,
    SessionError,
    SessionPlayback,
    SessionRecording,
    load_session,
    save_session,
)
from app.text import UserError
from app.web.engine import CommandError
from app.web.recording_controls import (
    RecordingControls,
    csv_file,
    safe_stem,
    session_file,
    video_file,
)
from app.web.snapshot import History, Snapshot


def sessions_dir_for(data_dir: FsPath) -> FsPath:
    """Sessions live next to the paths: ``<data dir>/../sessions``."""
    return FsPath(data_dir).parent / "sessions"


class LiveRecording:
    """A :class:`SessionRecording` plus per-client push notes (only changes are noted)."""

    def __init__(self) -> None:
        self.rec = SessionRecording()
        self._last: dict[int, np.ndarray] = {}
        self.human = HumanLog()

    def start(self, sim: Any, scenario_name: str, name: str | None = None) -> float:
        self.rec.start(sim, scenario_name, per_client=True, name=name, human_inputs=True)
        return float(self.rec._meta["s0"])

    def note_human(self, sim: Any, hands: Any, typed: list, clock_s: float) -> None:
        """The spring anchors and typed forces, for closed-loop replay (app.human_replay);
        only while ``sim`` is the recorded simulation (a rebuild ends what it sees)."""
        if sim is self.rec.sim:
            self.human.note(sim, hands, typed, clock_s)

    @property
    def sim(self) -> Any:
        return self.rec.sim

    def note_hands(self, forces: dict[int, np.ndarray], tick: int) -> None:
        for cid, f in forces.items():
            last = self._last.get(cid)
            if last is None or not np.array_equal(last, f):
                self._last[cid] = np.array(f, dtype=float)
                self.rec.note_client_push(f"browser-{cid}", tick, f)

    def stop(self) -> Session:
        return self.rec.stop()


# ----------------------------------------------------------------------------- commands
@dataclass(frozen=True)
class StartRecording:
    name: str = "session"
    client_id: int | None = None
    on_done: Callable[[float], None] | None = None  # gets s0

    def apply_to(self, engine: Any) -> None:
        if engine.recording is not None:
            raise CommandError("recording: already recording; stop first")
        engine.playback = None
        engine.playing = True
        live = LiveRecording()
        s0 = live.start(engine.sim, engine.scenario.name, name=self.name)
        engine.recording = live
        if self.on_done is not None:
            self.on_done(s0)


@dataclass(frozen=True)
class StopRecording:
    client_id: int | None = None
    on_done: Callable[[Session], None] | None = None

    def apply_to(self, engine: Any) -> None:
        live = engine.recording
        if live is None:
            raise CommandError("recording: not recording")
        engine.recording = None
        session = live.stop()
        engine.last_session = session
        if self.on_done is not None:
            self.on_done(session)


@dataclass(frozen=True)
class ShowFrame:
    """Pause the live sim and show a replayed snapshot."""

    snapshot: Snapshot
    history: History | None = None  # the plots' 10 s window ending at the shown instant
    client_id: int | None = None

    def apply_to(self, engine: Any) -> None:
        if engine.recording is not None:
            raise CommandError("replay: stop the recording first")
        engine.playing = False
        engine.playback = self.snapshot
        engine.playback_history = self.history
        engine.last = self.snapshot


@dataclass(frozen=True)
class BackToLive:
    client_id: int | None = None

    def apply_to(self, engine: Any) -> None:
        engine.playback = None
        engine.playback_history = None
        engine.playing = True


# ----------------------------------------------------------------------------- playback
class PlaybackView:
    """Frames of a session as :class:`Snapshot` objects (body poses from the plant qpos)."""

    def __init__(self, playback: SessionPlayback, model: mujoco.MjModel) -> None:
        self.pb = playback
        self.model = model
        self.data = mujoco.MjData(model)
        self._lock = threading.Lock()

    def snapshot_at(self, t: float) -> tuple[Snapshot, dict[str, Any]]:
        fr = self.pb.frame_at(t)
        with self._lock:
            d = self.data
            d.qpos[:6] = fr["qpos"]
            mujoco.mj_kinematics(self.model, d)
            xpos, xmat = d.xpos.copy(), d.xmat.reshape(-1, 3, 3).copy()
        path = self.pb.segments[fr["segment"]].path
        _, R = path.frame_at(min(max(fr["s"], 0.0), 1.0))
        tcp, r_d = np.array(fr["tcp"]), np.array(fr["r_d"])
        snap = Snapshot(
            clock_s=fr["t"],
            s=fr["s"],
            mode=(fr["mode_name"] or str(fr["mode"])).upper(),
            v=fr["v"],
            c=fr["c"],
            tcp=tcp,
            r_d=r_d,
            R_tnb=np.asarray(R, dtype=float),
            f_ext=np.array(fr["f_base"]),
            f_tnb=np.array(fr["f_tnb"]),
            push=np.array(fr["push"]),
            body_xpos=xpos,
            body_xmat=xmat,
            err_mm=float(np.linalg.norm(tcp - r_d)) * 1e3,
            inner=self.pb.session.inner,
            playing=False,
            scenario=f"replay: {self.pb.session.name}",
        )
        return snap, fr

    def history_at(self, t: float) -> History:
        """The plots' window (10 s at 50 Hz) of the recording, ending at time t [s]."""
        hist = History()
        rows = self.pb.rows
        if not len(rows):
            return hist
        i_end = self.pb.index_at(t)
        step = max(1, round(hist.period / self.pb.dt))
        i0 = max(0, i_end - hist.n * step + 1)
        idx = np.arange(i_end, i0 - 1, -step)[::-1]  # ends exactly at the instant
        c = INDEX
        err = np.linalg.norm(
            rows[idx, c["x"] : c["z"] + 1] - rows[idx, c["xd"] : c["zd"] + 1], axis=1
        )
        block = np.column_stack(
            [
                rows[idx, c["t"]],
                rows[idx, c["s"]],
                rows[idx, c["ft"]],
                rows[idx, c["fn"]],
                rows[idx, c["fb"]],
                rows[idx, c["v"]],
                rows[idx, c["c"]],
                err * 1e3,
            ]
        )[-hist.n :]
        hist.data[: len(block)] = block
        hist.trail[:] = rows[idx[-1], c["x"] : c["z"] + 1]
        hist.count = len(block)
        return hist


def frame_text(fr: dict[str, Any]) -> str:
    ft = fr["f_tnb"]
    h = fr["push"]
    return (
        f"▶ **t** {fr['t']:.3f} s · **s** {fr['s']:.4f} · **mode** {fr['mode_name']} · "
        f"**v** {fr['v'] * 1e3:.1f} mm/s · **c** {fr['c']:.0f} N·s/m · "
        f"**f** t/n/b {ft[0]:.1f} / {ft[1]:.1f} / {ft[2]:.1f} N · "
        f"**push** {np.linalg.norm(h):.1f} N"
    )


# ----------------------------------------------------------------------------- GUI
class RecordingPanel:
    def __init__(self, server: Any, engine: Any, put: Callable, sessions_dir: FsPath) -> None:
        self.server = server
        self.engine = engine
        self.put = put
        self.sessions_dir = FsPath(sessions_dir)
        self.session: Session | None = None  # the last recording
        self.view: PlaybackView | None = None
        self.recording = False
        self._lock = threading.Lock()
        self._scrub_t: float | None = None
        self._scrub_cond = threading.Condition()
        self._scrub_closed = False
        gui = server.gui
        with gui.add_folder("Recording", expand_by_default=False):
            self.controls = RecordingControls(gui)
            c = self.controls
            self.name, self.record_btn, self.stop_btn = c.name, c.record, c.stop
            self.csv_btn, self.dl_btn, self.message = c.csv, c.download, c.message
            assert c.video is not None
            self.video_btn = c.video
            self.save_btn = gui.add_button(
                "Save session",
                disabled=True,
                hint="Saves the recording as a session file in the sessions folder.",
            )
            self.pick = gui.add_dropdown(
                "saved session",
                self._saved_names() or ("(none)",),
                hint="A session file from the sessions folder, newest first.",
            )
            self.load_btn = gui.add_button(
                "Load for replay",
                hint="Opens the chosen session for replay with the time slider below.",
            )
            self.last_btn = gui.add_button(
                "Replay last recording",
                disabled=True,
                hint="Opens the recording just made for replay.",
            )
            self.scrub = gui.add_slider(
                "replay time [s]",
                0.0,
                1.0,
                0.001,
                0.0,
                disabled=True,
                hint="The moment of the replay shown [s]; drag it to scrub through the "
                "session (the live simulation waits).",
            )
            self.live_btn = gui.add_button(
                "Back to live",
                disabled=True,
                hint="Leaves the replay and shows the live simulation again.",
            )
            self.frame_md = gui.add_markdown("")
            self.say(f"sessions: `{self.sessions_dir}`")
            from app.web.compare_panel import CompareControls

            self.compare = CompareControls(gui, self)
        self.record_btn.on_click(self._on_record)
        self.stop_btn.on_click(self._on_stop)
        self.csv_btn.on_click(self._on_csv)
        self.video_btn.on_click(self._on_video)
        self._rendering = False
        self.video_size = "1280x720"  # of "Download video" [px]; tests use a smaller one
        self.save_btn.on_click(self._on_save)
        self.dl_btn.on_click(self._on_download)
        self.load_btn.on_click(self._on_load)
        self.last_btn.on_click(self._on_last)
        self.scrub.on_update(self._on_scrub)
        self.live_btn.on_click(self._on_live)
        self._scrubber = threading.Thread(target=self._scrub_loop, name="guidesim-scrub",
                                          daemon=True)  # fmt: skip
        self._scrubber.start()

    def say(self, text: str) -> None:
        self.controls.say(text)

    def _saved_names(self) -> list[str]:
        try:
            files = sorted(self.sessions_dir.glob("*.json"), key=lambda f: f.stat().st_mtime)
        except OSError:
            return []
        return [f.name for f in reversed(files)]

    # -- recording -------------------------------------------------------------------------
    def _on_record(self, e: Any) -> None:
        def started(s0: float) -> None:
            self.recording = True
            self.controls.show_started(s0)

        self.put(StartRecording(self.controls.session_name(), e.client_id, started))

    def _on_stop(self, e: Any) -> None:
        def stopped(session: Session) -> None:
            self.recording = False
            self.session = session
            self.controls.show_stopped(session.duration_s, len(session.events))
            for b in (self.save_btn, self.last_btn):
                b.disabled = False

        self.put(StopRecording(e.client_id, stopped))

    def stop_and_wait(self, timeout: float = 10.0) -> Session:
        """For tests / scripts: stop the recording and return the session."""
        box: list[Session] = []
        self.put(StopRecording(None, box.append))
        t_end = time.monotonic() + timeout
        while not box and time.monotonic() < t_end:
            time.sleep(0.01)
        if not box:
            raise SessionError("recording: stop timed out")
        self.session = box[0]
        return box[0]

    def save_last(self) -> FsPath:
        if self.session is None:
            raise SessionError("session: nothing recorded yet")
        stamp = time.strftime("%Y%m%d-%H%M%S")
        file = self.sessions_dir / f"{safe_stem(self.session.name)}-{stamp}.json"
        self.sessions_dir.mkdir(parents=True, exist_ok=True)
        save_session(self.session, file)
        return file

    def _worker(self, fn: Callable[[], str], e: Any) -> None:
        """Run a slow action (a replay) off the GUI callback."""
        self.controls.in_background(fn, getattr(e, "client", None))

    def _on_csv(self, e: Any) -> None:
        def run() -> str:
            if self.session is None:
                raise SessionError("session: nothing recorded yet")
            self.say("… replaying for the CSV…")
            name, data = csv_file(self.session)
            if e.client is not None:
                e.client.send_file_download(name, data)
            return f"sent {name} ({len(data)} bytes)"

        self._worker(run, e)

    def render_video(self) -> tuple[str, bytes]:
        """The last recording as (file name, MP4 bytes); slow, call off the GUI thread."""
        session = self.session
        if session is None:
            raise SessionError("video: nothing recorded yet")
        with self._lock:
            if self._rendering:
                raise SessionError("video: already rendering one; wait for it")
            self._rendering = True
        self.video_btn.disabled = True
        try:
            self.say("… rendering the video: replaying the session…")
            return video_file(
                session,
                self.video_size,
                lambda f: self.say(f"… rendering the video: {100 * f:.0f} %"),
            )
        finally:
            with self._lock:
                self._rendering = False
            self.video_btn.disabled = False

    def _on_video(self, e: Any) -> None:
        def run() -> str:
            name, data = self.render_video()
            if e.client is not None:
                e.client.send_file_download(name, data)
            return f"sent {name} ({len(data) / 1e6:.1f} MB)"

        self._worker(run, e)

    def _on_save(self, e: Any) -> None:
        try:
            file = self.save_last()
        except (UserError, OSError) as exc:
            self.say(f"✗ **Refused:** {exc}")
            return
        names = self._saved_names()
        self.pick.options = names
        self.pick.value = file.name
        self.say(f"saved `{file}`")

    def _on_download(self, e: Any) -> None:
        if self.session is None or e.client is None:
            return
        name, data = session_file(self.session)
        e.client.send_file_download(name, data)
        self.say(f"sent {name}")

    # -- replay ----------------------------------------------------------------------------
    def open_playback(self, session: Session) -> PlaybackView:
        """Replay ``session`` (slow: runs the simulation) and enable the scrubber."""
        view = PlaybackView(SessionPlayback(session), self.engine.sim.plant.model)
        with self._lock:
            self.view = view
        self.scrub.max = max(view.pb.duration_s, 0.002)
        self.scrub.value = 0.0
        self.scrub.disabled = False
        self.live_btn.disabled = False
        self.show(view.pb.dt)
        return view

    def _on_load(self, e: Any) -> None:
        name = self.pick.value

        def run() -> str:
            if name == "(none)":
                raise SessionError("replay: no saved session")
            file = self.sessions_dir / FsPath(name).name
            self.say(f"… replaying {name}…")
            self.open_playback(load_session(file))
            return f"replay of **{name}**: drag the time slider"

        self._worker(run, e)

    def _on_last(self, e: Any) -> None:
        def run() -> str:
            if self.session is None:
                raise SessionError("replay: nothing recorded yet")
            self.say("… replaying the last recording…")
            self.open_playback(self.session)
            return "replay of the last recording: drag the time slider"

        self._worker(run, e)

    def show(self, t: float) -> Snapshot:
        """Show the replay at time t (pauses the live sim)."""
        with self._lock:
            view = self.view
        if view is None:
            raise SessionError("replay: load a session first")
        snap, fr = view.snapshot_at(t)
        self.put(ShowFrame(snap, view.history_at(t)))
        self.frame_md.content = frame_text(fr)
        return snap

    def _on_scrub(self, e: Any) -> None:
        if e.client is None:
            return
        with self._scrub_cond:  # latest-wins: the scrub thread builds the frame
            self._scrub_t = float(self.scrub.value)
            self._scrub_cond.notify()

    def close(self, timeout: float = 2.0) -> None:
        """End the scrub thread (the server is stopping) and wait for it."""
        with self._scrub_cond:
            self._scrub_closed = True
            self._scrub_cond.notify()
        self._scrubber.join(timeout)

    def _scrub_loop(self) -> None:
        while True:
            with self._scrub_cond:
                while self._scrub_t is None and not self._scrub_closed:
                    self._scrub_cond.wait()
                t = self._scrub_t
                if self._scrub_closed or t is None:  # t is None only once closed
                    return
                self._scrub_t = None
            try:
                self.show(t)
            except (UserError, ValueError) as exc:
                self.say(f"✗ {exc}")

    def _on_live(self, e: Any) -> None:
        self.put(BackToLive(e.client_id))
        self.frame_md.content = ""
        self.say("back to the live simulation")
