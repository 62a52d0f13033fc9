"""A worker process that steps many student simulations in one loop.

Each student session is one :class:`~app.web.engine.SimEngine` (its own MuJoCo plant,
controller, pushes and settings). A worker owns several; the classroom starts one worker per
core (:mod:`app.classroom.hub`), so the sessions spread over the cores without sharing a GIL,
and a crash or a divergence inside one session's tick touches only that session (the engine
restarts it at rest, :meth:`SimEngine.recover`).

The loop: apply the messages that came in, advance every *running* session to wall time
(each paced on its own, at most ``MAX_CATCHUP`` ticks at once, the rest of a lag dropped and
counted), and every ``1 / refresh_hz`` send one batch with a :class:`Snapshot` of each
session that ran (the state leaves at the refresh rate, never per tick). A session that is
paused or has nobody watching is skipped: it costs nothing until it resumes (its pacing
restarts from the moment it resumes, so it never fast-forwards).

Messages in (tuples): ``("open", sid, scenario)``, ``("cmd", sid, command)``,
``("watch", sid, bool)``, ``("close", sid)``, ``("stop",)``.
Messages out: ``("ready",)`` once, ``("states", [(sid, packed Snapshot, stats)], cpu_s)``,
``("events", sid, [Event], settings)``, ``("closed", sid)``.
"""

from __future__ import annotations

import contextlib
import gc
import time
from dataclasses import dataclass
from typing import Any

MAX_CATCHUP = 250  # ticks a session may catch up at once: a 0.25 s stall of a busy machine
LOOP_PERIOD_S = 0.01  # a worker steps its sessions every 10 ms of wall time (10 ticks each)
SETTING_KEYS = ("admittance.f_v", "admittance.f_th", "admittance.c_min", "admittance.c_max")


@dataclass
class SessionStats:
    """Bookkeeping of one session; sent with every snapshot."""

    ticks: int = 0  # ticks run while running [-]
    run_wall_s: float = 0.0  # wall time spent running [s]
    dropped_s: float = 0.0  # sim time skipped because the worker fell behind [s]
    diverged: int = 0


class Session:
    """One student's engine and its pacing (all in the worker process)."""

    def __init__(self, sid: str, scenario: str) -> None:
        from app.scenario import load_scenario
        from app.web.engine import SimEngine

        self.sid = sid
        self.engine = SimEngine(load_scenario(scenario))
        self.watched = True
        self.dirty = True  # changed since the last batch (a command while paused)
        self.stats = SessionStats()
        self._wall_ref = 0.0
        self._done = 0
        self._was_running = False
        self._speed = 1.0
        self._path = self.engine.scenario.path
        self.path_n = 0  # bumped when the engine's path changes (the pages redraw it)

    @property
    def running(self) -> bool:
        return self.watched and self.engine.playing

    def advance(self, now: float) -> None:
        eng = self.engine
        if not self._was_running or eng.speed != self._speed:
            self._wall_ref, self._done, self._speed = now, 0, eng.speed
            self._was_running = True
            return
        due = int((now - self._wall_ref) * self._speed / eng.dt) - self._done
        if due > MAX_CATCHUP:
            self.stats.dropped_s += (due - MAX_CATCHUP) * eng.dt
            self._done += due - MAX_CATCHUP
            due = MAX_CATCHUP
        try:
            for _ in range(due):
                eng.tick()
        except Exception as exc:  # non-finite state deep in the controller, a bad plug-in
            eng.recover(f"{type(exc).__name__}: {exc}")
        self._done += due
        self.stats.ticks += due

    def stopped(self) -> None:
        """Called when the session stops running (paused or nobody watching)."""
        self._was_running = False

    def next_due(self) -> float:
        return self._wall_ref + (self._done + 1) * self.engine.dt / self._speed

    def settings(self) -> dict[str, Any]:
        eng = self.engine
        values = {k: eng.setting_value(k) for k in SETTING_KEYS}
        values["inner"] = eng.inner
        values["playing"] = eng.playing
        if eng.scenario.path is not self._path:
            self._path = eng.scenario.path
            self.path_n += 1
        values["path"] = (self.path_n, self._path)
        from app.classroom.recording import recording_state

        values.update(recording_state(eng))
        return values


def release_free_memory() -> None:
    """Give freed heap pages back to the OS (glibc keeps them otherwise, so the RSS of a
    worker whose sessions ended would not show it); a no-op without glibc."""
    import ctypes
    import ctypes.util

    with contextlib.suppress(OSError, AttributeError):
        ctypes.CDLL(ctypes.util.find_library("c") or "libc.so.6").malloc_trim(0)


class Sender:
    """Sends from a thread of its own, so a slow reader (the web server busy drawing pages)
    never blocks the simulation loop: a batch of snapshots not yet sent is replaced by the
    newer one; events and replies are always sent, in order."""

    def __init__(self, conn: Any) -> None:
        import threading

        self.conn = conn
        self._pending: list[tuple[Any, ...]] = []
        self._cv = threading.Condition()
        self.dropped_batches = 0
        threading.Thread(target=self._run, name="worker-sender", daemon=True).start()

    def send(self, msg: tuple[Any, ...]) -> None:
        with self._cv:
            if msg[0] == "states":  # merge with a batch not yet sent: newest per session
                merged: dict[str, Any] = {}
                for m in self._pending:
                    if m[0] == "states":
                        merged.update((item[0], item) for item in m[1])
                        self.dropped_batches += 1
                if merged:
                    merged.update((item[0], item) for item in msg[1])
                    msg = ("states", list(merged.values()), msg[2])
                    self._pending = [m for m in self._pending if m[0] != "states"]
            self._pending.append(msg)
            self._cv.notify()

    def _run(self) -> None:
        while True:
            with self._cv:
                while not self._pending:
                    self._cv.wait()
                msg = self._pending.pop(0)
            try:
                self.conn.send(msg)
            except (BrokenPipeError, OSError):
                return


def run_worker(conn: Any, refresh_hz: float = 25.0) -> None:
    """The worker's main loop (the target of a ``multiprocessing.Process``)."""
    import queue

    import app.web.engine  # noqa: F401  (the heavy imports, before "ready")
    from app.classroom.wire import pack
    from app.web import commands as cmd

    HANDS = (cmd.HandGrab, cmd.HandMove, cmd.HandRelease)
    conn.send(("ready",))
    out = Sender(conn)

    sessions: dict[str, Session] = {}
    period = 1.0 / refresh_hz
    clock = time.perf_counter
    next_pub = clock()
    run_since: dict[str, float] = {}
    cpu0 = time.process_time()
    while True:
        while conn.poll():
            msg = conn.recv()
            kind = msg[0]
            if kind == "stop":
                return
            sid = msg[1]
            if kind == "open":
                sessions[sid] = Session(sid, msg[2])
                out.send(("events", sid, [], sessions[sid].settings()))
            elif kind == "close":
                sessions.pop(sid, None)
                run_since.pop(sid, None)
                gc.collect()  # the plant's MjData and the engine's buffers go now
                release_free_memory()
                out.send(("closed", sid))
            elif sid in sessions:
                s = sessions[sid]
                if kind == "watch":
                    s.watched = bool(msg[2])
                elif kind == "cmd":
                    try:
                        s.engine.apply(msg[2])
                    except Exception as exc:  # a bug in a command must not end the worker
                        s.engine.recover(f"{type(exc).__name__} in a command: {exc}")
                    s.dirty = True
                    if not isinstance(msg[2], HANDS):
                        out.send(("events", sid, [], s.settings()))
        now = clock()
        for sid, s in sessions.items():
            if s.running:
                if sid not in run_since:
                    run_since[sid] = now
                s.advance(now)
            elif sid in run_since:
                s.stats.run_wall_s += now - run_since.pop(sid)
                s.stopped()
        if now >= next_pub:
            for sid, s in sessions.items():
                events = []
                while True:
                    try:
                        events.append(s.engine.outbox.get_nowait())
                    except queue.Empty:
                        break
                if events:
                    s.stats.diverged = s.engine.diverged
                    out.send(("events", sid, events, s.settings()))
            batch = []
            for sid, s in sessions.items():
                if s.running or s.dirty:
                    s.dirty = False
                    wall = s.stats.run_wall_s + (now - run_since.get(sid, now))
                    rtf = s.stats.ticks * s.engine.dt / wall if wall > 0 else 0.0
                    s.engine.snapshot(rtf, 0.0, s.stats.dropped_s)
                    stats = (s.stats.ticks, wall, s.stats.dropped_s, bool(s.engine.hands.anchors))
                    batch.append((sid, pack(s.engine.last), stats))
            out.send(("states", batch, time.process_time() - cpu0))
            next_pub += period
            if next_pub < now:
                next_pub = now + period
        # Sleep until the next batch, at most LOOP_PERIOD_S while sessions run (they then
        # catch up a few ticks each): a wake-up per 1 ms tick cost more than the tick.
        running = any(s.running for s in sessions.values())
        wake = min(next_pub, now + LOOP_PERIOD_S) if running else next_pub
        conn.poll(max(wake - clock(), 0.0))  # a message wakes it early
