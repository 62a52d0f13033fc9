"""What every recording page shares: the Record / Stop / Download widgets and the files they
send, wherever the simulation runs.

The single-robot server's Recording folder (:mod:`app.web.recording_panel`) and each
classroom student page (:mod:`app.classroom.recording`) build the same
:class:`RecordingControls`; they differ only in where the recorded
:class:`~app.session.Session` is (the panel holds it; in the classroom it stays in the
worker process that runs the student's simulation and comes back on request).

The files: :func:`session_file` (the session JSON, ``<name>.json``), :func:`csv_file` (the
session replayed, bit-identical rows, one per 1 ms tick: ``<name>-trajectory.csv``; in a
thread) or :func:`csv_file_in_child` (the same file from ``guidesim run`` in a low-priority
child process), and :func:`video_file` (``guidesim render`` in a low-priority child
process: ``<name>.mp4``).
"""

from __future__ import annotations

import re
import threading
from collections.abc import Callable
from typing import Any

from app.session import Session, SessionPlayback
from app.text import UserError

RECORD_HINT = (
    "Restarts the robot at rest and records everything (pushes, setting changes) until "
    "Stop recording, for exact replay."
)


def safe_stem(name: str) -> str:
    """A file-name stem from a session name: lower case, ``[a-z0-9._-]``, at most 60."""
    stem = re.sub(r"[^a-z0-9._-]+", "-", name.lower()).strip("-.") or "session"
    return stem[:60]


def session_file(session: Session) -> tuple[str, bytes]:
    """(file name, bytes) of the session file."""
    return f"{safe_stem(session.name)}.json", session.to_bytes()


def csv_file(session: Session) -> tuple[str, bytes]:
    """(file name, bytes) of ``trajectory.csv`` of the session: replays it (slow: call off
    the GUI and simulation threads)."""
    return f"{safe_stem(session.name)}-trajectory.csv", SessionPlayback(session).csv_bytes()


def csv_file_in_child(
    session: Session, *, timeout_s: float = 900.0, nice: int = 10
) -> tuple[str, bytes]:
    """The same file as :func:`csv_file`, made by ``guidesim run SESSION --no-plots`` in a
    child process at a lower CPU priority (as :mod:`app.render.job` renders a video): the
    replay then holds neither the web server's GIL nor the cores the live simulations
    need first. Costs the child's start-up (a few seconds)."""
    import os
    import subprocess
    import sys
    import tempfile
    from pathlib import Path as FsPath

    from app.session import SessionError, save_session

    with tempfile.TemporaryDirectory(prefix="guidesim-csv-") as tmp:
        src, out = FsPath(tmp) / "session.json", FsPath(tmp) / "out"
        save_session(session, src)
        cmd = [sys.executable, "-m", "app.cli", "run", str(src), "--out", str(out), "--no-plots"]
        try:
            proc = subprocess.run(
                cmd,
                stdin=subprocess.DEVNULL,
                capture_output=True,
                text=True,
                timeout=timeout_s,
                preexec_fn=lambda: os.nice(nice),
            )
        except subprocess.TimeoutExpired:
            raise SessionError(f"csv: the replay took more than {timeout_s:g} s") from None
        csv = out / "trajectory.csv"
        if proc.returncode != 0 or not csv.exists():
            lines = [x.strip() for x in proc.stderr.splitlines() if x.strip()]
            why = lines[-1] if lines else f"exit {proc.returncode}"
            raise SessionError(f"csv: the replay failed: {why}")
        return f"{safe_stem(session.name)}-trajectory.csv", csv.read_bytes()


def video_file(
    session: Session, size: str, progress: Callable[[float], None] | None = None
) -> tuple[str, bytes]:
    """(file name, MP4 bytes) of the session, rendered in a child process (slow)."""
    from app.render.job import render_session_mp4

    return f"{safe_stem(session.name)}.mp4", render_session_mp4(
        session, size=size, progress=progress
    )


class RecordingControls:
    """The shared widgets, built into the GUI folder that is open when it is made:
    ``name``, ``record``, ``stop``, ``csv``, (``video``), ``download`` and ``message``."""

    def __init__(self, gui: Any, *, video: bool = True, default_name: str = "demo") -> None:
        self.name = gui.add_text(
            "session name", default_name, hint="The name the next recording is saved under."
        )
        self.record = gui.add_button("Record", color="red", hint=RECORD_HINT)
        self.stop = gui.add_button(
            "Stop recording", disabled=True, hint="Ends the recording in progress."
        )
        self.csv = gui.add_button(
            "Download trajectory CSV",
            disabled=True,
            hint="Sends the recording's trajectory, one row per 1 ms tick, as a CSV file.",
        )
        self.video = (
            gui.add_button(
                "Download video",
                disabled=True,
                hint="Renders the stopped recording as an MP4 (1280x720, 30 fps) with the "
                "path, r_d, the TNB frame and the push drawn in; takes a while, the live "
                "simulation keeps running.",
            )
            if video
            else None
        )
        self.download = gui.add_button(
            "Download session",
            disabled=True,
            hint="Sends the recording's session file (JSON) to your browser.",
        )
        self.message = gui.add_markdown("")
        self.file_buttons = [b for b in (self.csv, self.video, self.download) if b is not None]

    def session_name(self) -> str:
        return str(self.name.value) or "session"

    def say(self, text: str) -> None:
        self.message.content = text

    def show_started(self, s0: float) -> None:
        self.say(f"● **recording** — the simulation restarted at rest at s = {s0:.3f}")
        self.record.disabled = True
        self.stop.disabled = False

    def show_stopped(self, duration_s: float | None, n_events: int = 0) -> None:
        """Not recording; ``duration_s`` of the recording that can be downloaded, or None."""
        self.record.disabled = False
        self.stop.disabled = True
        if duration_s is not None:
            self.say(f"■ recorded **{duration_s:.2f} s** ({n_events} events)")
        for b in self.file_buttons:
            b.disabled = duration_s is None

    def in_background(self, fn: Callable[[], str], client: Any = None) -> threading.Thread:
        """Run a slow action (a replay, a render) in a thread; its result or its one-line
        refusal goes to the message (and a refusal to ``client`` as a notification)."""

        def run() -> None:
            try:
                self.say(fn())
            except (UserError, OSError) as exc:
                self.say(f"✗ **Refused:** {exc}")
                if client is not None:
                    client.add_notification(
                        "Refused", str(exc), auto_close_seconds=6.0, color="red"
                    )

        t = threading.Thread(target=run, name="guidesim-rec-worker", daemon=True)
        t.start()
        return t
