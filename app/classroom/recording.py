"""Each student's own recording, kept where the student's simulation runs.

The recording is the single-robot server's (:class:`~app.web.recording_panel.StartRecording`
/ :class:`~app.web.recording_panel.StopRecording`, a :class:`~app.session.Session` of the
engine's inputs), made in the worker process that ticks the student's engine; the stopped
session stays there (``engine.last_session``). Everything crosses the hub's one channel
each way:

- in: ``StartRecording`` / ``StopRecording`` (no callbacks: the state goes out with the
  session's settings, ``recording_state``), and :class:`FetchRecording` for a download;
- out: the settings (recording or not, what was recorded) and a :class:`RecordingFile`
  event holding the session file, addressed to the page that asked.

The page turns the session file into what was asked for (:mod:`app.web.recording_controls`:
the file itself, or the trajectory CSV by replaying it, bit-identical to the live ticks, in
a low-priority child process, one at a time for the class).
A student page can only ask its own session (the server routes its commands there); the
teacher may ask any student's.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass
from typing import Any

from app.session import parse_session
from app.web.engine import CommandError
from app.web.recording_controls import RecordingControls, csv_file_in_child, session_file

WHAT = ("session", "csv")  # what a download asks for


def recording_state(engine: Any) -> dict[str, Any]:
    """The recording part of a session's settings (worker side): ``recording`` (None, or
    the start s0 [-]) and ``recorded`` (None, or name, duration [s], events and an id that
    changes with every new recording)."""
    live = engine.recording
    last = engine.last_session
    return {
        "recording": None if live is None else float(live.rec._meta["s0"]),
        "recorded": None
        if last is None
        else (id(last), last.name, float(last.duration_s), len(last.events)),
    }


@dataclass(frozen=True)
class RecordingFile:
    """Event out of a worker: the last recording's session file, for ``client_id``."""

    client_id: int | None
    what: str  # one of WHAT
    data: bytes  # the session file (JSON)


@dataclass(frozen=True)
class FetchRecording:
    """Command in: send the last stopped recording of this session to ``client_id``."""

    client_id: int | None
    what: str = "session"

    def apply_to(self, engine: Any) -> None:
        if self.what not in WHAT:
            raise CommandError(f"recording: unknown download {self.what!r}")
        if engine.last_session is None:
            raise CommandError("recording: nothing recorded yet (Record, then Stop recording)")
        engine.outbox.put(RecordingFile(self.client_id, self.what, engine.last_session.to_bytes()))


# One replay for a CSV at a time in the whole class, in a low-priority child process
# (about 0.1 s of CPU per second recorded): the students' simulations keep the cores.
_REPLAYS = threading.Semaphore(1)


def deliver(file: RecordingFile, client: Any, say: Any) -> None:
    """Send what ``file`` was asked for to ``client`` (a thread for a CSV); ``say(text)``
    reports on the asking page."""
    try:
        session = parse_session(file.data, "the recording")
    except Exception as exc:  # a worker's bytes: should not happen
        say(f"✗ **Refused:** {exc}")
        return
    if file.what == "session":
        name, data = session_file(session)
        client.send_file_download(name, data)
        say(f"sent {name} ({len(data)} bytes)")
        return

    def run() -> None:
        say("… replaying the recording for the CSV…")
        try:
            with _REPLAYS:
                name, data = csv_file_in_child(session)
            client.send_file_download(name, data)
        except Exception as exc:  # a page that closed, a replay that failed
            say(f"✗ **Refused:** {type(exc).__name__}: {exc}")
            return
        say(f"sent {name} ({len(data)} bytes)")

    threading.Thread(target=run, name="guidesim-class-csv", daemon=True).start()


class StudentRecording:
    """A student page's Recording folder: the shared controls, wired to the student's
    session through ``put`` (checked by the server, like every student command)."""

    def __init__(self, gui: Any, put: Any, default_name: str = "session") -> None:
        from app.web.recording_panel import StartRecording, StopRecording

        with gui.add_folder("Recording", expand_by_default=False):
            self.controls = RecordingControls(gui, video=False, default_name=default_name)
        c = self.controls
        c.record.on_click(lambda e: put(StartRecording(c.session_name(), e.client_id)))
        c.stop.on_click(lambda e: put(StopRecording(e.client_id)))
        c.csv.on_click(lambda e: self._fetch(put, e, "csv"))
        c.download.on_click(lambda e: self._fetch(put, e, "session"))
        self._shown: Any = object()

    def _fetch(self, put: Any, e: Any, what: str) -> None:
        self.controls.say("… asking for the recording…")
        put(FetchRecording(e.client_id, what))

    def show(self, settings: dict[str, Any]) -> None:
        """Bring the buttons in line with the session's recording state (only on change)."""
        key = (settings.get("recording"), settings.get("recorded"))
        if key == self._shown or "recording" not in settings:
            return
        self._shown = key
        s0, recorded = key
        if s0 is not None:
            self.controls.show_started(s0)
        else:
            self.controls.show_stopped(*(recorded[2:] if recorded else (None,)))
