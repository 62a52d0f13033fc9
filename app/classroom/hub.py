"""The web server's side of the worker processes: sessions in, snapshots and events out.

:class:`Hub` starts ``workers`` processes (:func:`app.classroom.worker.run_worker`, one per
core by default; *spawn*, not *fork*: the server's threads must not be copied), gives each
new session to the worker with the fewest, forwards commands, and keeps the latest snapshot
of every session (one receiver thread per worker writes it; readers take the whole tuple,
so no lock is needed per read). A worker that dies takes only its own sessions: they are
marked lost and the teacher sees it; the others run on.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import threading
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from app.classroom.wire import unpack
from app.classroom.worker import run_worker
from app.web.snapshot import Snapshot


@dataclass
class SessionState:
    """What the server knows of one session (written by a receiver thread)."""

    worker: int
    snap: Snapshot | None = None
    ticks: int = 0
    run_wall_s: float = 0.0
    dropped_s: float = 0.0
    pushing: bool = False
    settings: dict[str, Any] = field(default_factory=dict)
    frames: int = 0  # snapshots received
    lost: str = ""  # why the session is gone (its worker died), else ""


READY_TIMEOUT_S = 120.0


def default_workers() -> int:
    return max(1, min(len(os.sched_getaffinity(0)), 8))


class Hub:
    """Sessions spread over worker processes; thread-safe for the server's callbacks."""

    def __init__(
        self,
        workers: int | None = None,
        refresh_hz: float = 25.0,
        on_events: Callable[[str, list[Any]], None] | None = None,
    ) -> None:
        ctx = multiprocessing.get_context("spawn")
        self.on_events = on_events or (lambda sid, events: None)
        self.sessions: dict[str, SessionState] = {}
        self.worker_cpu_s: list[float] = []
        self._procs: list[Any] = []
        self._conns: list[Any] = []
        self._send_locks: list[threading.Lock] = []
        self._threads: list[threading.Thread] = []
        self._closed: dict[str, threading.Event] = {}
        self._lock = threading.Lock()
        self._ready: list[threading.Event] = []
        for i in range(workers or default_workers()):
            parent, child = ctx.Pipe()
            proc = ctx.Process(
                target=run_worker, args=(child, refresh_hz), name=f"guidesim-worker-{i}"
            )
            proc.daemon = True
            proc.start()
            child.close()
            self._procs.append(proc)
            self._conns.append(parent)
            self._send_locks.append(threading.Lock())
            self.worker_cpu_s.append(0.0)
            self._ready.append(threading.Event())
            t = threading.Thread(target=self._receive, args=(i,), name=f"guidesim-hub-{i}")
            t.daemon = True
            t.start()
            self._threads.append(t)
        for i, ready in enumerate(self._ready):  # imports take seconds on a busy machine
            if not ready.wait(READY_TIMEOUT_S):
                self.stop()
                raise RuntimeError(f"classroom worker {i} did not start in {READY_TIMEOUT_S} s")

    # -- to the workers ------------------------------------------------------------------
    def _send(self, worker: int, msg: tuple[Any, ...]) -> None:
        # A worker that is gone: its receiver marks its sessions lost.
        with self._send_locks[worker], contextlib.suppress(BrokenPipeError, OSError):
            self._conns[worker].send(msg)

    def open(self, sid: str, scenario: str = "helix-cvf") -> None:
        with self._lock:
            counts = [0] * len(self._procs)
            for st in self.sessions.values():
                counts[st.worker] += 1
            alive = [i for i, p in enumerate(self._procs) if p.is_alive()] or [0]
            worker = min(alive, key=lambda i: counts[i])
            self.sessions[sid] = SessionState(worker)
        self._send(worker, ("open", sid, scenario))

    def command(self, sid: str, command: Any) -> None:
        st = self.sessions.get(sid)
        if st is not None:
            self._send(st.worker, ("cmd", sid, command))

    def watch(self, sid: str, watched: bool) -> None:
        """Nobody watching: the worker skips the session until someone watches again."""
        st = self.sessions.get(sid)
        if st is not None:
            self._send(st.worker, ("watch", sid, watched))

    def close(self, sid: str, wait_s: float = 0.0) -> bool:
        """End a session (its worker frees it); with ``wait_s`` wait for the worker's reply."""
        with self._lock:
            st = self.sessions.pop(sid, None)
            done = self._closed.setdefault(sid, threading.Event())
        if st is None:
            return False
        self._send(st.worker, ("close", sid))
        return done.wait(wait_s) if wait_s > 0 else True

    def stop(self) -> None:
        for i in range(len(self._procs)):
            self._send(i, ("stop",))
        for p in self._procs:
            p.join(3.0)
            if p.is_alive():
                p.terminate()
                p.join(1.0)
        for c in self._conns:
            c.close()

    def worker_pids(self) -> list[int]:
        return [int(p.pid) for p in self._procs if p.pid is not None]

    def worker_rss_mb(self) -> list[float]:
        """Resident memory of each worker process [MB] (from /proc)."""
        return [rss_mb(pid) for pid in self.worker_pids()]

    # -- from the workers ----------------------------------------------------------------
    def _receive(self, worker: int) -> None:
        conn = self._conns[worker]
        while True:
            try:
                msg = conn.recv()
            except (EOFError, OSError):
                break
            kind = msg[0]
            if kind == "states":
                for sid, packed, (ticks, wall, dropped, pushing) in msg[1]:
                    st = self.sessions.get(sid)
                    if st is not None:
                        st.snap, st.ticks, st.run_wall_s = unpack(packed), ticks, wall
                        st.dropped_s, st.pushing = dropped, pushing
                        st.frames += 1
                self.worker_cpu_s[worker] = msg[2]
            elif kind == "events":
                st = self.sessions.get(msg[1])
                if st is not None:
                    st.settings = msg[3]
                    if msg[2]:
                        self.on_events(msg[1], msg[2])
            elif kind == "ready":
                self._ready[worker].set()
            elif kind == "closed":
                with self._lock:
                    ev = self._closed.pop(msg[1], None)
                if ev is not None:
                    ev.set()
        code = self._procs[worker].exitcode
        for st in list(self.sessions.values()):
            if st.worker == worker:
                st.lost = f"its worker process ended (exit code {code})"


def rss_mb(pid: int | str = "self") -> float:
    try:
        with open(f"/proc/{pid}/status") as fh:
            for line in fh:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return float("nan")
