"""One run of a comparison or sweep, exactly as ``guidesim run`` does it, from plain inputs.

A :class:`Case` holds only strings and numbers (the source's file *text*, the inner loop's
name or plug-in spec ``file.py:Class``, ``--set`` overrides, seed, realism profile), so it
can be shipped to a Ray worker on another machine, which resolves everything itself.
:func:`execute` does what ``guidesim run`` does — :func:`app.runner.make_config` then
:func:`app.runner.run_scenario` for a scenario, :func:`app.session.replay` for a session —
and returns the summary, the report's extra measures (:mod:`app.report.measures`) and one
flat dict of summary figures (:func:`figures`), the columns of a sweep's table.

For a session, ``overrides`` and the realism apply to its starting configuration; parameter
changes recorded during the session (its "params" events) still happen when they happened,
and ``inner`` replaces the recorded inner loop throughout (recorded switches are skipped).
The figures of a session with restarts are those of its last segment, like its summary.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import time
from dataclasses import dataclass, field
from pathlib import Path as FsPath
from typing import Any

import numpy as np

from app.realism import Realism
from app.realism_profiles import PROFILES, profile
from app.recorder import INDEX
from app.text import UserError

REALISM_PROFILES = tuple(PROFILES)  # app/realism_profiles.py

# The summary figures of one run [unit in the name]; every sweep row has all of them.
FIGURES = (
    "rmse_path_mm",  # eqs. (23)-(24)
    "max_path_error_mm",
    "max_cart_error_mm",
    "final_s",
    "time_to_goal_s",  # first t with s >= 1 (NaN if never)
    "max_speed_mps",
    "human_ft_mean_abs_n",  # the human's tangential effort: mean |h·t| while pushing
    "human_ft_impulse_ns",  # ∫|h·t| dt up to the goal (or the end)
    "peak_push_n",  # peak interaction force: max ‖h‖ applied by the human
    "peak_sensed_n",  # max ‖f_ext‖ the controller saw (conditioned F/T)
    "torque_rate_rms_norm_nm_per_s",  # chattering: RMS dτ/dt, norm over the joints
    "hf_torque_rms_norm_nm",  # chattering: torque RMS above 50 Hz, norm over the joints
    "false_human_mode_share",
    "sim_wall_s",  # wall time of the simulation loop [s]
    "us_per_tick",
)


class CaseError(UserError):
    """A case cannot be built (unknown realism profile, unreadable source); one line."""


@dataclass(frozen=True)
class Case:
    """One run's inputs, all plain values (see the module docstring)."""

    source: str  # a built-in scenario name, or the JSON text of a scenario/session file
    source_name: str  # what tables show: the name or the file's name
    inner: str = "smc"
    overrides: tuple[tuple[str, Any], ...] = ()
    seed: int = 0
    realism: str = "default"
    admittance: str = "paper"  # registered admittance law (scenarios; a session keeps its own)
    duration_s: float | None = None  # run only the first duration_s [s] (None: all)
    closed_loop: bool = True  # sessions: replay the hand (anchors), not the recorded forces
    base_dir: str | None = None  # a scenario file's folder (its relative path references)
    keep_rows: bool = False

    def inputs(self) -> dict[str, Any]:
        """What identifies the run (the table's input columns, and the key's hash)."""
        return {
            "source": self.source_name,
            "source_sha": hashlib.sha256(self.source.encode("utf-8")).hexdigest()[:12],
            "inner": self.inner,
            "seed": self.seed,
            "realism": self.realism,
            "duration_s": self.duration_s,
            "closed_loop": self.closed_loop,
            # only when not the paper's law, so the keys of existing sweep tables still match
            **({"admittance": self.admittance} if self.admittance != "paper" else {}),
            **{f"set:{k}": v for k, v in self.overrides},
        }

    @property
    def key(self) -> str:
        """A hash of :meth:`inputs`: a row of the sweep table is finished iff its key is there."""
        text = json.dumps(self.inputs(), sort_keys=True, default=repr)
        return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]


@dataclass
class CaseResult:
    case: Case
    summary: dict[str, Any] | None  # None if the run failed
    extras: dict[str, Any] = field(default_factory=dict)
    figures: dict[str, float] = field(default_factory=dict)
    rows: np.ndarray | None = None
    error: str | None = None
    wall_s: float = 0.0  # including set-up [s]
    note: str = ""  # e.g. "open-loop: the session has no recorded anchors"
    path: Any = None  # the followed path (with the rows, for plots)

    @property
    def ok(self) -> bool:
        return self.summary is not None


def source_of(ref: str) -> tuple[str, str, str | None]:
    """(source, source_name, base_dir) of a built-in scenario name or a file path."""
    from app.scenario import BUILTIN_SCENARIOS

    if ref in BUILTIN_SCENARIOS:
        return ref, ref, None
    file = FsPath(ref)
    try:
        text = file.read_text("utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise CaseError(f"{ref}: not a built-in scenario nor a readable file ({exc})") from None
    return text, file.name, str(file.resolve().parent)


def realism_profile(name: str, seed: int) -> Realism:
    if name not in REALISM_PROFILES:
        raise CaseError(
            f"realism: unknown profile {name!r} (this build knows: {', '.join(REALISM_PROFILES)})"
        )
    return profile(name, seed)


def is_session_text(source: str) -> bool:
    return source.lstrip().startswith("{") and '"guidesim-session"' in source[:2000]


def execute(case: Case) -> CaseResult:
    """Run one case; a user error or a diverged plant is a failed result, not an exception."""
    from app.errors import USER_ERRORS
    from controllers import ControllerError

    failures: tuple[type[BaseException], ...] = (
        *USER_ERRORS,
        ControllerError,
        np.linalg.LinAlgError,
    )  # PlantDivergedError among them
    wall0 = time.perf_counter()
    try:
        res = _run_session(case) if is_session_text(case.source) else _run_scenario(case)
    except failures as exc:
        res = CaseResult(case, None, error=f"{type(exc).__name__}: {exc}")
    res.wall_s = time.perf_counter() - wall0
    return res


def preflight(cases: list[Case], what: str = "inner") -> None:
    """Build and tick each distinct controller for 2 ms (the real code path): a bad name or
    plug-in is bad input (:class:`CaseError`, one line) before any long run starts."""
    seen: set[str] = set()
    for case in cases:
        if case.inner in seen:
            continue
        seen.add(case.inner)
        res = execute(dataclasses.replace(case, duration_s=0.002, keep_rows=False))
        if not res.ok:
            raise CaseError(f"{what} {case.inner!r}: {res.error}")


def _run_scenario(case: Case) -> CaseResult:
    from app.report.measures import extras
    from app.runner import make_config, run_scenario
    from app.scenario import BUILTIN_SCENARIOS, load_scenario, parse_scenario

    if case.source in BUILTIN_SCENARIOS:
        scenario = load_scenario(case.source)
    else:
        base = FsPath(case.base_dir) if case.base_dir else None
        scenario = parse_scenario(case.source, case.source_name, base)
    if case.duration_s is not None and case.duration_s < scenario.duration_s:
        scenario.duration_s = float(case.duration_s)
        # the report's checks (push windows, regions) refer to the whole scenario
        scenario.spec = scenario.spec.model_copy(update={"checks": {}})
    config = make_config(
        scenario,
        inner=case.inner,
        overrides=dict(case.overrides),
        seed=case.seed,
        realism=realism_profile(case.realism, case.seed),
        admittance=case.admittance,
    )
    result = run_scenario(scenario, config)
    more = extras(result.rows, scenario.path, result.summary, result.sim.dt)
    return _result(case, result.summary, more, result.rows, scenario.path)


def _run_session(case: Case) -> CaseResult:
    from app.report.measures import extras
    from app.session import parse_session, replay
    from app.settings import apply_overrides

    if case.admittance != "paper":
        raise CaseError(f"admittance {case.admittance!r}: a session replays with its own law")
    session = parse_session(case.source, case.source_name)
    realism = session.realism
    if case.realism != "default" or case.seed != session.seed:
        realism = realism_profile(case.realism, case.seed)
    params, realism = apply_overrides(session.params, realism, dict(case.overrides))
    ticks = session.ticks
    if case.duration_s is not None:
        ticks = min(ticks, round(float(case.duration_s) / session.dt))
    session = dataclasses.replace(session, params=params, realism=realism, ticks=ticks)
    closed = case.closed_loop and session.human_inputs
    note = ""
    if (
        case.closed_loop
        and not session.human_inputs
        and any(e[1] == "push" for e in session.events)
    ):
        note = "open-loop: the session has no recorded spring anchors (version 1 file)"
    wall0 = time.perf_counter()
    result = replay(session, inner=case.inner, closed_loop=closed)
    wall = time.perf_counter() - wall0
    last = result.segments[-1]
    rows = result.rows[last.first_row :]
    summary = dict(result.summary)
    summary["wall_s"] = wall
    summary["us_per_tick"] = wall / max(len(result.rows), 1) * 1e6
    summary.setdefault("torque_rate_rms_nm_per_s", [0.0] * 6)
    more = extras(rows, last.path, summary, session.dt)
    res = _result(case, summary, more, rows, last.path)
    res.note = note
    return res


def _result(
    case: Case, summary: dict[str, Any], more: dict[str, Any], rows: np.ndarray, path: Any
) -> CaseResult:
    figs = figures(summary, more, rows)
    if not case.keep_rows:
        return CaseResult(case, summary, more, figs)
    return CaseResult(case, summary, more, figs, rows, path=path)


def figures(summary: dict[str, Any], more: dict[str, Any], rows: np.ndarray) -> dict[str, float]:
    """The flat summary figures (:data:`FIGURES`) of one run."""
    h = rows[:, INDEX["hx"] : INDEX["hz"] + 1]
    f = rows[:, INDEX["fx"] : INDEX["fz"] + 1]
    goal = summary.get("reached_goal_s")
    out = {
        "rmse_path_mm": summary["rmse_path_mm"],
        "max_path_error_mm": summary["max_path_error_mm"],
        "max_cart_error_mm": summary["max_cart_error_mm"],
        "final_s": summary["final_s"],
        "time_to_goal_s": float("nan") if goal is None else goal,
        "max_speed_mps": summary["max_speed_mps"],
        "human_ft_mean_abs_n": more["human_ft_mean_abs_n"],
        "human_ft_impulse_ns": more["human_ft_impulse_ns"],
        "peak_push_n": float(np.linalg.norm(h, axis=1).max()) if len(h) else 0.0,
        "peak_sensed_n": float(np.linalg.norm(f, axis=1).max()) if len(f) else 0.0,
        "torque_rate_rms_norm_nm_per_s": more["torque_rate_rms_norm_nm_per_s"],
        "hf_torque_rms_norm_nm": more["hf_torque_rms_norm_nm"],
        "false_human_mode_share": more["false_human_mode_share"],
        "sim_wall_s": summary["wall_s"],
        "us_per_tick": summary["us_per_tick"],
    }
    return {k: float(out[k]) for k in FIGURES}
