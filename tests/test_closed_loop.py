"""Short closed-loop runs on the real MuJoCo plant with the default realism."""

from __future__ import annotations

import json

import numpy as np
import pytest

from app.metrics import summarize
from app.recorder import INDEX
from app.runner import make_config, run_scenario
from app.scenario import parse_scenario
from controllers import INNER_LOOPS


def _scenario(pushes, duration=2.0, f_v=0.0, path="paper-helix"):
    return parse_scenario(
        json.dumps(
            {
                "format": "guidesim-scenario",
                "version": 1,
                "name": "test",
                "path": path,
                "duration_s": duration,
                "set": {"admittance.f_v": f_v},
                "pushes": pushes,
            }
        )
    )


def _run(sc, **kw):
    return run_scenario(sc, make_config(sc, **kw))


def _push(direction, magnitude, start=0.4, end=10.0, frame="tnb"):
    return {
        "start_s": start,
        "end_s": end,
        "frame": frame,
        "direction": direction,
        "magnitude_n": magnitude,
        "ramp_s": 0.2,
    }


def test_tangential_push_advances_normal_push_does_not():
    along = _run(_scenario([_push([1, 0, 0], 30)]))
    across_n = _run(_scenario([_push([0, 1, 0], 30)]))
    across_b = _run(_scenario([_push([0, 0, 1], 30)]))
    assert along.summary["final_s"] > 0.02  # ~35 mm/s for 1.4 s on a 1.26 m path
    assert across_n.summary["final_s"] < 1e-4
    assert across_b.summary["final_s"] < 1e-4
    for r in (along, across_n, across_b):
        assert r.summary["rmse_path_mm"] < 0.1


def test_free_motion_tracks_the_helix():
    res = _run(_scenario([], duration=3.0, f_v=40.0))
    s = res.summary
    assert s["rmse_path_mm"] < 0.05
    assert s["final_s"] == pytest.approx((3.0 - 0.2) * (40 / 750) / 1.2606, rel=0.05)
    assert s["max_speed_mps"] <= 0.2667


@pytest.mark.parametrize("magnitude", [1000.0])
def test_extreme_push_stays_stable_and_under_the_speed_limit(magnitude):
    res = _run(_scenario([_push([1, 0.3, 0.2], magnitude, start=0.5, end=1.5)], duration=2.0))
    rows = res.rows
    assert np.all(np.isfinite(rows))
    assert res.summary["max_speed_mps"] <= res.config.params.admittance.top_speed + 1e-12
    tau = rows[:, INDEX["tau1"] : INDEX["tau6"] + 1]
    limit = res.sim.plant.torque_limit
    assert np.all(np.abs(tau) <= limit + 1e-9)


def test_runs_are_deterministic_for_a_seed():
    sc = _scenario([_push([1, 0.2, 0], 20)], duration=1.0)
    a = _run(sc, seed=3).rows
    b = _run(sc, seed=3).rows
    c = _run(sc, seed=4).rows
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)


@pytest.mark.parametrize("inner", INNER_LOOPS)
def test_every_inner_loop_follows_the_path(inner):
    res = _run(_scenario([], duration=1.5, f_v=40.0), inner=inner)
    assert res.summary["rmse_path_mm"] < 1.0
    assert res.summary["final_s"] > 0.03


def test_summary_is_computed_from_the_rows():
    res = _run(_scenario([], duration=1.0, f_v=40.0))
    again = summarize(res.rows, res.scenario.path, 1e-3)
    assert again["rmse_path_mm"] == res.summary["rmse_path_mm"]
    d = res.scenario.path.distance_to(res.rows[:, 2:5])
    assert res.summary["rmse_path_mm"] == pytest.approx(np.sqrt(np.mean(d**2)) * 1e3)
