"""``guidesim bench --cli``: the command line as a user meets it, whole processes.

- ``guidesim --help``: wall time of the whole process [s];
- ``guidesim run SCENARIO --out DIR`` (plots included): wall time of the whole process
  against the simulated time it covers (``duration_s`` of its ``summary.json``); the ratio
  simulated / wall is the whole-process real-time factor.
Each is run ``runs`` times as a fresh subprocess of this Python (``-m app.cli``, the same
entry point as the installed ``guidesim``); the best run (the least disturbed by other
work on the machine) and the median are reported. The first run of each also warms the
numba cache and the OS file cache and is not counted. The CPU time (user + system) of each
child is reported too, its own output processes included (``guidesim run`` writes the CSV
and the plots in two children while it simulates, :mod:`app.output_children`): on a busy
machine it stays close to the idle wall time. On two idle cores the wall time of ``run``
is below its CPU time, as the children work while the simulation runs.
"""

from __future__ import annotations

import json
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path as FsPath
from typing import Any


def _timed(args: list[str]) -> tuple[float, float]:
    """(wall, CPU) seconds of one ``guidesim ARGS`` process; CPU = user + system time of the
    child, which a busy machine stretches much less than the wall time."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "app.cli", *args], check=True, capture_output=True)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)


def run_bench_cli(scenario: str = "helix-fm", runs: int = 5) -> dict[str, Any]:
    """Wall times [s] of ``--help`` and of ``run SCENARIO`` as whole processes."""
    with tempfile.TemporaryDirectory(prefix="guidesim-bench-") as tmp:
        out = FsPath(tmp) / "run"
        _timed(["--help"])
        helps = [_timed(["--help"]) for _ in range(runs)]
        _timed(["run", scenario, "--out", str(out)])
        run_times = [_timed(["run", scenario, "--out", str(out)]) for _ in range(runs)]
        summary = json.loads((out / "summary.json").read_text())
    help_s = [w for w, _ in helps]
    run_s = [w for w, _ in run_times]
    sim_s = float(summary["duration_s"])
    best, median = min(run_s), statistics.median(run_s)
    return {
        "runs": runs,
        "help_best_s": min(help_s),
        "help_median_s": statistics.median(help_s),
        "help_cpu_best_s": min(c for _, c in helps),
        "run_cpu_best_s": min(c for _, c in run_times),
        "scenario": scenario,
        "simulated_s": sim_s,
        "run_best_s": best,
        "run_median_s": median,
        "realtime_factor_best": sim_s / best,
        "realtime_factor_median": sim_s / median,
        "run_in_process_sim_s": float(summary["wall_s"]),
    }


def format_result(res: dict[str, Any]) -> str:
    return "\n".join(
        [
            f"guidesim --help: {res['help_best_s'] * 1e3:.0f} ms "
            f"(best of {res['runs']}; median {res['help_median_s'] * 1e3:.0f} ms; "
            f"CPU {res['help_cpu_best_s'] * 1e3:.0f} ms)",
            f"guidesim run {res['scenario']} (whole process, plots included): "
            f"{res['run_best_s']:.2f} s for {res['simulated_s']:.1f} s simulated "
            f"= {res['realtime_factor_best']:.1f}x real time "
            f"(best of {res['runs']}; median {res['run_median_s']:.2f} s "
            f"= {res['realtime_factor_median']:.1f}x); "
            f"CPU {res['run_cpu_best_s']:.2f} s; "
            f"the simulation loop alone: {res['run_in_process_sim_s']:.2f} s",
        ]
    )
