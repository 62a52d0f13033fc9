"""The sim thread: applies queued commands between ticks and paces ticks to wall time.

Sim time follows wall time × speed. When the thread falls behind (GC pause, a rebuild after
a realism change, a busy machine) it catches up at most ``max_catchup`` ticks at once and
drops the rest of the lag, so the robot never fast-forwards; the dropped time is counted.
"""

from __future__ import annotations

import queue
import threading
import time
from collections import deque

from app.web import commands as cmd
from app.web.engine import SimEngine

# Publish a snapshot at most every 10 ms of wall time; with 20 ms batches (below) that is one
# per batch, 50 Hz: the scene refreshes at 40 Hz and the plots' history samples at 50 Hz
# (every snapshot >= 20 ms of sim time after the last sample), so a faster rate would only
# cost the sim thread (a snapshot copies ~30 arrays, measured ~25 µs: ~1.3 µs per tick now).
SNAPSHOT_PERIOD_S = 0.01

# Step in batches of 20 ms of sim time (20 ticks), then sleep. On the 2-core VM the first
# ticks after any pause are slow (the first 150-700 µs, the next few 60-160 µs, then ~35 µs:
# caches and the core's idle state), so a thread that woke for every 1 ms tick spent ~200 µs
# of CPU a tick, and 20-tick batches about half that (README, "Where a server tick goes";
# `guidesim bench-serve`). A push reaches the sim at most 20 ms late, within one 25 ms page
# refresh; longer batches would make the mouse spring lag.
STEP_PERIOD_S = 0.02
# Commands that wake the sleeping sim thread at once instead of waiting for the next batch: a
# hand let go (mouse up, or the page gone) must stop pushing within a page refresh even when
# the disconnect is noticed late in a batch.
URGENT: tuple[type, ...] = (cmd.HandRelease,)


def _where(exc: BaseException) -> str:
    """``file:line`` of the innermost frame that raised (so a one-line report can be traced)."""
    import traceback

    frames = traceback.extract_tb(exc.__traceback__)
    return f"at {frames[-1].filename}:{frames[-1].lineno}" if frames else "no traceback"


def run_paced(stop: threading.Event, period_s: float, step, what: str) -> None:  # type: ignore[no-untyped-def]
    """Call ``step()`` every ``period_s`` [s] until ``stop`` is set (a publisher's loop).

    An exception in a step is printed with ``what`` and where it was raised, and the loop
    goes on (a GUI hiccup must not stop the publisher); a late step is not made up for (the
    schedule restarts)."""
    next_t = time.perf_counter()
    while not stop.is_set():
        try:
            step()
        except Exception as exc:
            print(f"guidesim: {what}: {type(exc).__name__}: {exc} ({_where(exc)})")
        next_t += period_s
        delay = next_t - time.perf_counter()
        if delay > 0:
            time.sleep(delay)
        else:
            next_t = time.perf_counter()


class SimThread:
    """Runs :class:`SimEngine` in a daemon thread; ``commands`` is its only input."""

    def __init__(self, engine: SimEngine, max_catchup: int = 100) -> None:
        self.engine = engine
        self.commands: queue.SimpleQueue[cmd.Command] = queue.SimpleQueue()
        self.max_catchup = int(max_catchup)
        self.dropped_s = 0.0  # sim time skipped since start [s]
        self._stop = threading.Event()
        self._wake = threading.Event()  # set by an URGENT command: end the sleep now
        self._thread = threading.Thread(target=self._run, name="guidesim-sim", daemon=True)
        self._window: deque[tuple[float, int, float]] = deque()  # (wall, ticks, busy_s)
        self._busy_s = 0.0
        self._ticks = 0
        # CPU time of the sim thread itself [s] (ticks, commands and snapshots; not the time
        # spent waiting for the GIL while the publisher or Viser's loop runs) and its ticks.
        self.cpu_s = 0.0
        self.ticks = 0

    def put(self, command: cmd.Command) -> None:
        self.commands.put(command)
        if isinstance(command, URGENT):
            self._wake.set()

    def start(self) -> None:
        self._thread.start()

    def stop(self, timeout: float = 2.0) -> None:
        self._stop.set()
        self._thread.join(timeout)

    @property
    def alive(self) -> bool:
        return self._thread.is_alive()

    def _stats(self, now: float) -> tuple[float, float]:
        """(real-time factor, µs per tick) over the last second."""
        w = self._window
        w.append((now, self._ticks, self._busy_s))
        while len(w) > 2 and now - w[0][0] > 1.0:
            w.popleft()
        t0, n0, b0 = w[0]
        span, n = now - t0, self._ticks - n0
        rtf = n * self.engine.dt / span if span > 0 else 0.0
        us = (self._busy_s - b0) / n * 1e6 if n else 0.0
        return rtf, us

    def _run(self) -> None:
        eng = self.engine
        clock = time.perf_counter
        wall_ref, done, speed, was_playing = clock(), 0, eng.speed, eng.playing
        last_snap = 0.0
        cpu0 = time.thread_time()
        while not self._stop.is_set():
            try:
                eng.drain(self.commands)
            except Exception as exc:  # a bug in a command must not end the sim thread
                eng.recover(f"{type(exc).__name__} in a command: {exc}")
            now = clock()
            if eng.playing != was_playing or eng.speed != speed:
                wall_ref, done, speed, was_playing = now, 0, eng.speed, eng.playing
            if eng.playing:
                due = int((now - wall_ref) * speed / eng.dt) - done
                if due > self.max_catchup:
                    self.dropped_s += (due - self.max_catchup) * eng.dt
                    done += due - self.max_catchup
                    due = self.max_catchup
                t0 = clock()
                try:
                    for _ in range(due):
                        eng.tick()
                except Exception as exc:  # e.g. non-finite state deep in the controller
                    eng.recover(f"{type(exc).__name__}: {exc}", exc)
                t1 = clock()
                self._busy_s += t1 - t0
                self._ticks += due
                self.ticks += due
                done += due
            if now - last_snap >= SNAPSHOT_PERIOD_S:
                rtf, us = self._stats(now)
                eng.snapshot(rtf if eng.playing else 0.0, us, self.dropped_s)
                last_snap = now
                self.cpu_s = time.thread_time() - cpu0
            if eng.playing:
                next_due = wall_ref + done * eng.dt / speed + STEP_PERIOD_S
                delay = next_due - clock()
                if delay > 0 and self._wake.wait(delay):
                    self._wake.clear()  # its command is queued: drained at the loop's top
            else:
                time.sleep(0.005)
