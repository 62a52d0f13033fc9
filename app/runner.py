"""Run a scenario headless and write its results (``guidesim run``)."""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path as FsPath
from typing import TYPE_CHECKING, Any

import numpy as np

from app.metrics import path_distances, s_advance_in_windows, s_change_in_windows, summarize
from app.realism import Realism
from app.realism_profiles import describe, profile
from app.scenario import Scenario
from app.settings import apply_overrides, params_to_dict
from app.simulation import SimConfig, Simulation
from controllers import ControllerParams
from controllers.extensions import extensions
from controllers.registry import resolve_admittance, resolve_inner

if TYPE_CHECKING:
    from app.output_children import OutputChildren


@dataclass
class RunResult:
    scenario: Scenario
    config: SimConfig
    rows: np.ndarray  # (N, len(COLUMNS)) the trajectory
    summary: dict[str, Any]
    sim: Simulation
    path_error_m: np.ndarray | None = None  # (N,) eq. (23) per row, computed once for both


def make_config(
    scenario: Scenario,
    *,
    inner: str = "smc",
    overrides: dict[str, Any] | None = None,
    seed: int = 0,
    realism: Realism | None = None,
    admittance: str = "paper",
    profile_name: str | None = None,
) -> SimConfig:
    """The realism profile first (``profile_name``, else the scenario's ``realism.profile``,
    else ``default``), then the scenario's overrides, then the command line's (which win).

    ``inner``/``admittance``: registered names or ``file.py:Class`` plug-in specs; they are
    resolved first (a plug-in's ``--set`` group exists once it is loaded) and kept in the
    config in canonical form (a plug-in spec with an absolute file name)."""
    inner = resolve_inner(inner).name
    admittance = resolve_admittance(admittance).name
    scenario_set = dict(scenario.overrides)
    named = scenario_set.pop("realism.profile", None)
    if realism is not None:
        base_realism = realism
    elif profile_name is None and named is not None:
        base_realism = apply_overrides(
            ControllerParams(), Realism(seed=seed), {"realism.profile": named}
        )[1]
    else:
        base_realism = profile(str(profile_name or "default"), seed)
    params, real = apply_overrides(ControllerParams(), base_realism, scenario_set)
    params, real = apply_overrides(params, real, overrides or {})
    if real.seed != seed and "realism.seed" not in (overrides or {}):
        real = Realism(**{**asdict(real), "seed": seed})
    return SimConfig(params=params, realism=real, inner=inner, seed=seed, admittance=admittance)


STREAM_BLOCK = 5000  # rows per block handed to ``stream_rows`` during a run


def run_scenario(
    scenario: Scenario,
    config: SimConfig,
    progress=None,  # type: ignore[no-untyped-def]
    simulation_cls: type[Simulation] = Simulation,
    on_rows: Callable[[np.ndarray], None] | None = None,
    stream_rows: Callable[[np.ndarray], None] | None = None,
) -> RunResult:
    """Run headless; ``simulation_cls`` lets a study swap a part (e.g. the admittance law).

    ``stream_rows``: called during the run with each new block of recorded rows (about
    :data:`STREAM_BLOCK`, at a progress call) and with the rest when the run ends: every row
    once, in order (``guidesim run`` has the CSV formatted in a child process meanwhile).
    ``on_rows``: called with all the trajectory rows as soon as the simulation ends, before
    the summary is computed (``guidesim run`` hands them to its plotting processes)."""
    n = round(scenario.duration_s / 0.001) + 1
    sim = simulation_cls(scenario.path, config, scenario.schedule(config.seed), capacity=n)
    recorder = sim.recorder
    assert recorder is not None
    sent = 0

    def stream(final: bool = False) -> None:
        nonlocal sent
        assert recorder.n >= sent, "the recorder restarted during a run"
        if stream_rows is not None and (recorder.n - sent >= STREAM_BLOCK or final):
            stream_rows(recorder.rows[sent:])
            sent = recorder.n

    def progress_and_stream(i: int, total: int) -> None:
        if progress is not None:
            progress(i, total)
        stream()

    wall0 = time.perf_counter()
    sim.run(scenario.duration_s, progress_and_stream if stream_rows is not None else progress)
    stream(final=True)
    wall = time.perf_counter() - wall0
    assert stream_rows is None or sent == recorder.n
    if on_rows is not None:  # before the copy below: the plotting processes start sooner
        on_rows(recorder.rows)
    rows = recorder.rows.copy()
    cond = sim.controller.conditioner
    d = path_distances(rows, scenario.path)  # the summary and the error plot share it
    summary: dict[str, Any] = {
        "scenario": scenario.name,
        "inner": config.inner,
        "admittance": config.admittance,
        "seed": config.seed,
        "duration_s": scenario.duration_s,
        "wall_s": wall,
        "us_per_tick": wall / max(len(rows), 1) * 1e6,
        "path": scenario.path.to_spec(),
        "path_length_m": scenario.path.length,
        **summarize(rows, scenario.path, sim.dt, d),
        "top_speed_limit_mps": config.params.admittance.top_speed,
        "extensions": extensions(config.params, config.inner),
        "conditioning": {
            "noise_rms_n": cond.noise_rms,  # filtered noise measured in the tare [N]
            "f_th_effective_n": cond.threshold(config.params.admittance.f_th),
        },
        "realism": describe(config.realism),
        "params": params_to_dict(config.params),
    }
    if sim.view is not None:
        summary["measured"] = sim.view.summary(scenario.path)
    checks = scenario.spec.checks
    if "z_push_windows" in checks:
        summary["s_change_in_z_pushes"] = s_change_in_windows(rows, checks["z_push_windows"])
    if "free_windows" in checks:
        summary["s_advance_in_free_windows"] = s_advance_in_windows(rows, checks["free_windows"])
    if "regions" in checks:
        t = rows[:, 0]
        s = rows[:, 1]
        summary["regions"] = [
            {
                "t0": t0,
                "t1": t1,
                "s_min": float(s[(t >= t0) & (t <= t1)].min()),
                "s_max": float(s[(t >= t0) & (t <= t1)].max()),
            }
            for t0, t1 in checks["regions"]
        ]
    return RunResult(scenario, config, rows, summary, sim, d)


def _jsonable(obj: Any) -> Any:
    if isinstance(obj, dict):
        return {k: _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    return obj


def write_outputs(
    result: RunResult,
    out_dir: FsPath,
    plots: bool = True,
    children: OutputChildren | None = None,
) -> list[FsPath]:
    """``trajectory.csv``, ``summary.json`` and (unless ``plots`` is False) PNG plots.

    ``children``: the output processes that were streamed the run's rows
    (:mod:`app.output_children`); they get the path error and finish the CSV and the PNGs
    (``plots`` must be True), and this waits for them."""
    out_dir.mkdir(parents=True, exist_ok=True)
    summary = out_dir / "summary.json"
    if children is not None:
        assert plots and result.path_error_m is not None
        children.error(result.path_error_m)
        summary.write_text(json.dumps(result.summary, indent=2) + "\n")
        csv, *pngs = children.finish()
        return [csv, summary, *pngs]
    assert result.sim.recorder is not None
    csv = out_dir / "trajectory.csv"
    result.sim.recorder.write_csv(csv)
    summary.write_text(json.dumps(result.summary, indent=2) + "\n")
    written = [csv, summary]
    if plots:
        from app.plots import plot_run

        written += plot_run(
            result.rows,
            result.scenario.path,
            out_dir,
            result.scenario.name,
            path_error_m=result.path_error_m,
        )
    return written
