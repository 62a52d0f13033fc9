"""The floor under a classroom: what N student simulations cost with nothing else running.

    python scripts/sessions_floor_bench.py [--students 30] [--processes 2] [--seconds 5]

Splits N sessions (each a :class:`~app.web.engine.SimEngine` on helix-cvf, as a classroom
starts them) over P processes, as the classroom's workers do, and steps them round robin as
fast as they go: no web server, no pages, no pacing. It prints the CPU per session tick and
the share of the machine that N sessions at real time (1000 ticks per second each) would
take. Anything a classroom adds (drawing pages, websockets, the measuring clients) comes on
top of this.
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import time


def _worker(n: int, seconds: float, batch: int, out: multiprocessing.Queue) -> None:
    from app.scenario import load_scenario
    from app.web.engine import SimEngine

    engines = [SimEngine(load_scenario("helix-cvf")) for _ in range(n)]
    for e in engines:
        for _ in range(200):
            e.tick()
    out.put("ready")
    ticks, c0, t0 = 0, time.process_time(), time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        for e in engines:
            for _ in range(batch):
                e.tick()
        ticks += batch * n
    out.put((ticks, time.process_time() - c0))


def main() -> None:
    ap = argparse.ArgumentParser(description=(__doc__ or "").split("\n")[0])
    ap.add_argument("--students", type=int, default=30)
    ap.add_argument("--processes", type=int, default=len(os.sched_getaffinity(0)))
    ap.add_argument("--seconds", type=float, default=5.0)
    ap.add_argument("--batch", type=int, default=10, help="ticks per session per turn")
    args = ap.parse_args()
    ctx = multiprocessing.get_context("spawn")
    out: multiprocessing.Queue = ctx.Queue()
    sizes = [len(range(i, args.students, args.processes)) for i in range(args.processes)]
    procs = [ctx.Process(target=_worker, args=(n, args.seconds, args.batch, out)) for n in sizes]
    for p in procs:
        p.start()
    results: list[tuple[int, float]] = []
    while len(results) < len(procs):
        msg = out.get()
        if msg != "ready":
            results.append(msg)
    for p in procs:
        p.join()
    ticks = sum(r[0] for r in results)
    cpu = sum(r[1] for r in results)
    us = cpu / ticks * 1e6
    cores = len(os.sched_getaffinity(0))
    need = args.students * 1000 * us * 1e-6
    print(
        f"{args.students} sessions in {args.processes} processes: {us:.1f} µs CPU per session"
        f" tick; at real time they need {need:.2f} cores of the {cores}"
        f" (load average {os.getloadavg()[0]:.1f})"
    )


if __name__ == "__main__":
    main()
