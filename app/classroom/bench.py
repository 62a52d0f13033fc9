"""``guidesim bench-serve --classroom``: does every student's robot hold real time?

Starts the classroom server in this process (its worker processes step the sessions),
enrols ``students`` seats, and runs one light client per student (Viser's protocol,
:class:`~app.classroom.clients.ClassClient`) in a *separate* process, so the server's CPU
figures hold the server only. ``pushing`` of the clients hold their gizmo and move it on a
circle around the TCP (a spring push all the time); every robot that reaches the goal is
sent back to the start. After ``warmup`` seconds the run is measured for ``seconds``:

- per session: real-time factor = ticks × 1 ms / wall time;
- per client: scene refreshes received per second;
- the worker processes' CPU per session tick, the server's CPU share (main process and
  workers, 100 % = one core) and resident memory, in total and per session.
"""

from __future__ import annotations

import asyncio
import contextlib
import os
import statistics
import sys
import threading
import time
from typing import Any

from app.web import commands as cmd

PUSH_RADIUS_M = 0.03  # the pushing clients' gizmo circles the TCP at this radius
PUSH_PERIOD_S = 4.0


def process_cpu_s(pid: int) -> float:
    """User + system CPU time of process ``pid`` [s] (from /proc)."""
    with open(f"/proc/{pid}/stat") as fh:
        fields = fh.read().rpartition(")")[2].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _clients_main(conn: Any, port: int, code: str, seats: list[str], tcps: list[Any],
                  pushing: int, warmup: float, seconds: float) -> None:  # fmt: skip
    """The client process: connect, push, count refreshes; report through ``conn``."""
    import math

    from app.classroom.clients import ClassClient

    async def push(c: ClassClient, tcp: Any, stop: asyncio.Event) -> None:
        await c.drag_start()
        t0 = time.perf_counter()
        while not stop.is_set():
            a = 2 * math.pi * (time.perf_counter() - t0) / PUSH_PERIOD_S
            p = (tcp[0] + PUSH_RADIUS_M * math.cos(a), tcp[1] + PUSH_RADIUS_M * math.sin(a), tcp[2])
            await c.drag_to(p)
            await asyncio.sleep(0.05)
        await c.drag_end()

    async def main() -> None:
        clients = [ClassClient(port, code, seat) for seat in seats]
        await asyncio.gather(*(c.open(timeout=120.0) for c in clients))
        stop = asyncio.Event()
        pushers = [
            asyncio.create_task(push(c, tcp, stop))
            for c, tcp in zip(clients[:pushing], tcps[:pushing], strict=True)
        ]
        await asyncio.sleep(warmup)
        r0 = [c.refreshes for c in clients]
        conn.send(("mark",))
        t0 = time.perf_counter()
        await asyncio.sleep(seconds)
        wall = time.perf_counter() - t0
        rates = [(c.refreshes - r) / wall for c, r in zip(clients, r0, strict=True)]
        conn.send(("end", rates))
        stop.set()
        await asyncio.gather(*pushers, return_exceptions=True)
        for c in clients:
            await c.close()

    try:
        asyncio.run(main())
    except Exception as exc:
        conn.send(("error", f"{type(exc).__name__}: {exc}"))


def run_classroom_bench(
    students: int = 30,
    pushing: int = 10,
    seconds: float = 60.0,
    warmup: float = 5.0,
    workers: int | None = None,
) -> dict[str, Any]:
    import multiprocessing

    from app.classroom.app import ClassroomApp
    from app.classroom.gate import make_code
    from app.classroom.hub import rss_mb
    from app.web.bench_serve import _free_port

    pushing = max(0, min(pushing, students))
    code = make_code()
    with contextlib.redirect_stdout(sys.stderr):
        app = ClassroomApp(
            student_code=code,
            teacher_code=make_code(),
            port=_free_port(),
            max_students=students,
            grace_s=3600.0,
            workers=workers,
        ).start()
    stop = threading.Event()
    try:
        rss_workers0 = sum(app.hub.worker_rss_mb())
        seats = [f"bench-seat-{i:04d}-xxxxxxxx" for i in range(students)]
        for i, seat in enumerate(seats):
            app.enrol(seat, f"Student {i + 1:02d}")
        t_end = time.perf_counter() + 60.0 + 5.0 * students
        while any(app.hub.sessions[s].snap is None for s in seats):
            if time.perf_counter() > t_end:
                raise RuntimeError("bench: the sessions did not start")
            time.sleep(0.2)
        tcps = [app.hub.sessions[s].snap.tcp.tolist() for s in seats]  # type: ignore[union-attr]

        def keep_moving() -> None:
            while not stop.wait(0.2):
                for s in seats:
                    st = app.hub.sessions.get(s)
                    if st is not None and st.snap is not None and st.snap.mode == "GOAL":
                        app.hub.command(s, cmd.Reset())

        threading.Thread(target=keep_moving, daemon=True).start()
        ctx = multiprocessing.get_context("spawn")
        parent, child = ctx.Pipe()
        proc = ctx.Process(
            target=_clients_main,
            args=(child, app.port, code, seats, tcps, pushing, warmup, seconds),
            name="bench-clients",
        )
        proc.start()
        pids = [os.getpid(), *app.hub.worker_pids()]

        def sample() -> tuple[float, list[tuple[int, float]], list[float], list[float]]:
            ticks = [(app.hub.sessions[s].ticks, app.hub.sessions[s].run_wall_s) for s in seats]
            cpu = [process_cpu_s(p) for p in pids]
            return time.perf_counter(), ticks, cpu, list(app.hub.worker_cpu_s)

        msg = parent.recv()
        if msg[0] == "error":
            raise RuntimeError(f"bench clients: {msg[1]}")
        t0, ticks0, cpu0, wcpu0 = sample()
        drop0 = [app.hub.sessions[s].dropped_s for s in seats]
        msg = parent.recv()
        if msg[0] == "error":
            raise RuntimeError(f"bench clients: {msg[1]}")
        t1, ticks1, cpu1, wcpu1 = sample()
        rates: list[float] = msg[1]
        proc.join(30.0)
        wall = t1 - t0
        rtf = [(b[0] - a[0]) * 1e-3 / wall for a, b in zip(ticks0, ticks1, strict=True)]
        n_ticks = sum(b[0] - a[0] for a, b in zip(ticks0, ticks1, strict=True))
        cpu = [b - a for a, b in zip(cpu0, cpu1, strict=True)]
        rss_workers = sum(app.hub.worker_rss_mb())
        rss_main = rss_mb()
        dropped = [app.hub.sessions[s].dropped_s - d for s, d in zip(seats, drop0, strict=True)]
        res: dict[str, Any] = {
            "students": students,
            "pushing": pushing,
            "workers": len(pids) - 1,
            "seconds": round(wall, 2),
            "min_session_rtf": round(min(rtf), 4),
            "median_session_rtf": round(statistics.median(rtf), 4),
            "max_dropped_sim_s": round(max(dropped), 3),
            "us_per_session_tick": round(
                sum(b - a for a, b in zip(wcpu0, wcpu1, strict=True)) / max(n_ticks, 1) * 1e6, 1
            ),
            "min_refresh_hz": round(min(rates), 2),
            "median_refresh_hz": round(statistics.median(rates), 2),
            "cpu_percent": round(sum(cpu) / wall * 100.0, 1),
            "cpu_percent_main": round(cpu[0] / wall * 100.0, 1),
            "cpu_percent_workers": round(sum(cpu[1:]) / wall * 100.0, 1),
            "cpu_percent_per_session": round(sum(cpu) / wall * 100.0 / students, 2),
            "rss_mb": round(rss_main + rss_workers, 1),
            "rss_mb_main": round(rss_main, 1),
            "rss_mb_per_session": round((rss_workers - rss_workers0) / students, 2),
            "load_average": [round(x, 2) for x in os.getloadavg()],
            "cores": len(os.sched_getaffinity(0)),
        }
    finally:
        stop.set()
        with contextlib.redirect_stdout(sys.stderr):
            app.stop()
    return res


def format_result(r: dict[str, Any]) -> str:
    return (
        f"{r['students']} students ({r['pushing']} pushing), {r['workers']} workers,"
        f" {r['seconds']:.0f} s: session RTF min {r['min_session_rtf']:.4f} /"
        f" median {r['median_session_rtf']:.4f}, {r['us_per_session_tick']:.0f} µs per session"
        f" tick, refresh min {r['min_refresh_hz']:.1f} Hz / median {r['median_refresh_hz']:.1f}"
        f" Hz, CPU {r['cpu_percent']:.0f} % ({r['cpu_percent_per_session']:.1f} % per session),"
        f" RSS {r['rss_mb']:.0f} MB ({r['rss_mb_per_session']:.1f} MB per session),"
        f" load {r['load_average'][0]:.1f} on {r['cores']} cores"
    )
