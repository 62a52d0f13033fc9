"""Under ``hardware`` the F/T sensor feels the tool shaken by the drives' torque ripple.

Measured (helix FM, seed 0, ``guidesim run helix-fm --realism hardware [--set ...]``; report
section 8): as the profile is, the conditioned force while nobody pushes is 0.88 N rms, the
mode select takes 16.8 % of those ticks for a push and the goal comes at 28.95 s instead of
23.90 s. With ``realism.torque_ripple=0`` it is 0.05 N rms, no tick, 23.90 s; with the force
low-pass at 10 Hz (``conditioning.cutoff_hz=10``) 0.26 N rms, no tick, 23.90 s.
"""

from __future__ import annotations

import numpy as np
import pytest

from app.columns import INDEX
from app.report.measures import false_human_mode_share, idle_force_rms
from app.runner import make_config, run_scenario
from app.scenario import load_scenario

pytestmark = pytest.mark.slow


def _fm(**over: float) -> tuple[dict, np.ndarray]:  # type: ignore[type-arg]
    sc = load_scenario("helix-fm")
    run = run_scenario(sc, make_config(sc, profile_name="hardware", overrides=over))
    return run.summary, run.rows


def _idle_rms_by_hand(rows: np.ndarray) -> float:
    """The same quantity by another route: per-tick sums of squares, mask built separately."""
    t, hx, hy, hz = (rows[:, INDEX[k]] for k in ("t", "hx", "hy", "hz"))
    keep = [i for i in range(len(rows)) if t[i] > 0.5 and hx[i] == hy[i] == hz[i] == 0.0]
    sq = [
        rows[i, INDEX["fx"]] ** 2 + rows[i, INDEX["fy"]] ** 2 + rows[i, INDEX["fz"]] ** 2
        for i in keep
    ]
    return float(np.sqrt(np.mean(sq)))


@pytest.fixture(scope="module")
def on_time_s() -> float:
    """helix FM's arrival under ``default`` (the virtual force alone, no shaking)."""
    sc = load_scenario("helix-fm")
    return run_scenario(sc, make_config(sc)).summary["reached_goal_s"]


def test_the_shaken_tool_reads_as_a_push_and_the_robot_arrives_late(on_time_s: float) -> None:
    summary, rows = _fm()
    rms = idle_force_rms(rows)
    assert rms == pytest.approx(_idle_rms_by_hand(rows), rel=1e-9)
    # measured 0.88 N rms against f_th = 1.2 N, 16.8 % of idle ticks, 5.0 s late
    assert rms > 0.6
    assert false_human_mode_share(rows) > 0.10
    assert summary["reached_goal_s"] > on_time_s + 3.0


@pytest.mark.parametrize(
    ("override", "rms_max"),
    [({"realism.torque_ripple": 0.0}, 0.1), ({"conditioning.cutoff_hz": 10.0}, 0.4)],
)
def test_without_the_ripple_or_with_a_slower_filter_nothing_is_mistaken(
    override: dict[str, float], rms_max: float, on_time_s: float
) -> None:
    summary, rows = _fm(**override)
    assert idle_force_rms(rows) < rms_max  # measured 0.05 and 0.26 N
    assert false_human_mode_share(rows) == 0.0
    assert summary["reached_goal_s"] == pytest.approx(on_time_s, abs=0.05)


def test_the_full_report_plans_the_shake_runs_and_prints_them() -> None:
    """Report section 8's shake table: planned only with ``hardware``, one row per run."""
    from app.report.execute import ExperimentResult
    from app.report.experiments import make_plan
    from app.report.switches import shake_section

    assert make_plan(quick=True).shakes == {}
    plan = make_plan()
    overrides = {label: exp.overrides for (case, label), exp in plan.shakes.items()}
    assert overrides == {
        "the profile as it is": (),
        "torque ripple off": (("realism.torque_ripple", 0.0),),
        "force low-pass at 10 Hz": (("conditioning.cutoff_hz", 10.0),),
    }
    assert {e.realism for e in plan.shakes.values()} == {"hardware"}
    # the profile's own FM run is the one the threshold and profile sections use
    keys = {e.key for e in plan.unique()}
    assert plan.shakes[("FM", "the profile as it is")].key in keys
    assert (
        plan.profile_runs[("hardware", "FM")].key == plan.shakes[("FM", "the profile as it is")].key
    )

    def result(i: int) -> ExperimentResult:
        goal = None if i == 3 else 20.0 + i
        summary = {"reached_goal_s": goal, "final_s": 0.99 if goal is None else 1.0,
                   "rmse_path_mm": 0.5, "samples": 1000}  # fmt: skip
        extras = {"idle_force_rms_n": 0.1 * (i + 1), "false_human_mode_share": 0.01 * i}
        exp = list(plan.shakes.values())[i]
        return ExperimentResult(exp=exp, summary=summary, extras=extras)

    res = {e.key: result(i) for i, e in enumerate(plan.shakes.values())}
    text = "\n".join(shake_section(plan, res))
    body = [
        line for line in text.splitlines() if line.startswith("| FM") or line.startswith("| CVF")
    ]
    assert len(body) == 6
    assert body[1].startswith("| FM | torque ripple off | 0.2 | 10 (1 %) | 21 | 1 | 0.5 | ok |")
    assert "goal not reached (final s = 0.99)" in body[3]
