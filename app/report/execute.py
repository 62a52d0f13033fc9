"""Run a report's experiments, two at a time by default (one per core), in worker processes.

Each worker runs the sweep machinery's run function, :func:`app.sweep_run.execute` (what
``guidesim run`` and every ``guidesim sweep`` row do: :func:`app.runner.make_config` then
:func:`app.runner.run_scenario`, the admittance law included), and sends back the summary,
the report's extra measures (:mod:`app.report.measures`) and, only where a figure needs it,
the logged rows. The pool is a forked ``ProcessPoolExecutor``, not Ray: Ray's start-up (several
seconds, see the README's sweep section) would add to ``report --quick`` with nothing to
gain on one machine.
"""

from __future__ import annotations

import multiprocessing
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from app.report.experiments import Experiment
from app.report.progress import Progress


@dataclass
class ExperimentResult:
    exp: Experiment
    summary: dict[str, Any] | None  # None if the run failed
    extras: dict[str, Any] = field(default_factory=dict)
    rows: np.ndarray | None = None
    error: str | None = None  # e.g. "PlantDivergedError: ..." if the run failed
    wall_s: float = 0.0  # worker wall time including set-up [s]

    @property
    def ok(self) -> bool:
        return self.summary is not None


def run_experiment(exp: Experiment) -> ExperimentResult:
    """One run, exactly as a sweep row runs it (:func:`app.sweep_run.execute`: what
    ``guidesim run`` does, plus the report's measures)."""
    from app.report.scenarios import source_name
    from app.sweep_run import Case, execute

    wall0 = time.perf_counter()
    case = Case(
        exp.source,
        source_name(exp.source),
        inner=exp.inner,
        overrides=tuple(exp.overrides),
        seed=exp.seed,
        realism=exp.realism,
        admittance=exp.admittance,
        keep_rows=exp.keep_rows,
    )
    res = execute(case)
    wall = time.perf_counter() - wall0
    if not res.ok:
        return ExperimentResult(exp, None, error=res.error, wall_s=wall)
    return ExperimentResult(exp, res.summary, res.extras, res.rows, wall_s=wall)


def run_all(
    experiments: list[Experiment], jobs: int = 2, progress: Progress | None = None
) -> dict[str, ExperimentResult]:
    """Results by experiment key; ``jobs`` = 1 runs in this process."""
    results: dict[str, ExperimentResult] = {}
    costs = {e.key: e.cost for e in experiments}

    def done(res: ExperimentResult) -> None:
        results[res.exp.key] = res
        if progress is not None:
            note = res.error.split(":")[0] if res.error else ""
            progress.advance(costs[res.exp.key], res.exp.key, res.wall_s, note)

    if jobs <= 1:
        for exp in experiments:
            done(run_experiment(exp))
        return results
    ctx = multiprocessing.get_context("fork")
    with ProcessPoolExecutor(max_workers=jobs, mp_context=ctx) as pool:
        futures = [pool.submit(run_experiment, e) for e in experiments]
        for fut in as_completed(futures):
            done(fut.result())
    return results
