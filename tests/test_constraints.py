"""Constraint awareness: the robot stops smoothly before a limit and retracts freely."""

from __future__ import annotations

import json

import numpy as np
import pytest

from app.recorder import INDEX
from app.runner import make_config, run_scenario
from app.scenario import parse_scenario
from controllers import ConstraintMonitor, ConstraintParams, ControllerConfigError, smoothstep


def test_smoothstep_is_monotone_and_bounded():
    x = np.linspace(-1, 2, 301)
    y = np.array([smoothstep(v) for v in x])
    assert y.min() == 0.0 and y.max() == 1.0 and np.all(np.diff(y) >= 0)


def test_joint_factor_only_slows_motion_toward_the_limit():
    mon = ConstraintMonitor(-np.ones(6), np.ones(6), reach_max=1.0)
    q = np.zeros(6)
    q[2] = 1.0 - np.radians(5.0)  # 5° from the upper limit of joint 3
    toward = np.zeros(6)
    toward[2] = 1.0
    k, joint = mon.joint_factor(q, toward)
    assert 0.0 < k < 0.1 and joint == 2
    k, _ = mon.joint_factor(q, -toward)
    assert k == 1.0
    q[2] = 1.0 - np.radians(2.0)  # inside the stop margin (3°)
    assert mon.joint_factor(q, toward)[0] == 0.0


@pytest.mark.parametrize(
    "kwargs", [{"joint_zone": 0.01, "joint_stop": 0.02}, {"sing_stop": -1.0}, {"every_n_ticks": 0}]
)
def test_invalid_constraint_parameters(kwargs):
    with pytest.raises(ControllerConfigError, match="constraints"):
        ConstraintParams(**kwargs)


def test_stops_before_full_extension_then_retracts():
    """A line that leaves the workspace: the robot stops short of full extension without
    losing the path, and a backward push brings it back."""
    sc = parse_scenario(
        json.dumps(
            {
                "format": "guidesim-scenario",
                "version": 1,
                "name": "out-of-reach",
                "path": {
                    "format": "guidesim-path",
                    "version": 1,
                    "name": "out",
                    "type": "line",
                    "params": {"start": [0.30, 0.35, 0.20], "end": [0.62, 0.67, 0.20]},
                },
                "duration_s": 14.0,
                "set": {"admittance.f_v": 40},
                "pushes": [
                    {
                        "start_s": 10.0,
                        "end_s": 13.5,
                        "frame": "tnb",
                        "direction": [-1, 0, 0],
                        "magnitude_n": 40,
                        "ramp_s": 0.3,
                    }
                ],
            }
        )
    )
    res = run_scenario(sc, make_config(sc))
    rows = res.rows
    t, s = rows[:, INDEX["t"]], rows[:, INDEX["s"]]
    gain = rows[:, INDEX["gain"]]
    stopped = (t > 8.0) & (t < 9.9)
    assert s[stopped].max() < 1.0  # never reached the unreachable end
    v = rows[:, INDEX["v"]]
    assert np.abs(v[stopped]).max() < 1e-3  # creeping at most 1 mm/s toward the stop margin
    assert gain[stopped].max() < 0.05  # held by the constraint, not by the end stop
    assert res.sim.controller.constraints.reason == ""  # reason is cleared once pushed back
    assert s[-1] < s[stopped].max() - 0.05  # retracted when pushed back
    assert res.summary["max_path_error_mm"] < 0.5
    assert np.all(np.isfinite(rows))
