"""Extreme pushes: 1000 N steps, fast oscillation, pushes at both ends of the path.
The robot stays stable, torques stay within the drive limits, the speed limit holds."""

from __future__ import annotations

import json

import numpy as np
import pytest

from app.recorder import INDEX
from app.runner import make_config, run_scenario
from app.scenario import parse_scenario
from controllers import Mode

TAU = slice(INDEX["tau1"], INDEX["tau6"] + 1)


def _run(pushes, duration, f_v=40.0, path="paper-helix"):
    sc = parse_scenario(
        json.dumps(
            {
                "format": "guidesim-scenario",
                "version": 1,
                "name": "fault",
                "path": path,
                "duration_s": duration,
                "set": {"admittance.f_v": f_v},
                "pushes": pushes,
            }
        )
    )
    res = run_scenario(sc, make_config(sc))
    rows = res.rows
    assert np.all(np.isfinite(rows))
    assert np.all(np.abs(rows[:, TAU]) <= res.sim.plant.torque_limit + 1e-9)
    assert res.summary["max_speed_mps"] <= res.config.params.admittance.top_speed + 1e-12
    s = rows[:, INDEX["s"]]
    assert s.min() >= 0.0 and s.max() <= 1.0
    return res


@pytest.mark.parametrize("direction", [[1, 0, 0], [-1, 0, 0], [0, 1, 0], [0, 0, 1]])
def test_1000_newton_steps_overpower_the_arm_which_then_recovers(direction):
    """1000 N is far beyond what the RA605's drives can resist (its payload is 5 kg): the arm
    is thrown off the path, yields, and once released moves back and tracks again."""
    res = _run(
        [
            {
                "start_s": 0.5,
                "end_s": 1.5,
                "frame": "tnb",
                "direction": direction,
                "magnitude_n": 1000,
                "ramp_s": 0.0,
            }
        ],
        duration=16.0,
    )
    rows = res.rows
    mode = rows[:, INDEX["mode"]]
    assert Mode.YIELDING in mode and Mode.MOVING in mode
    t = rows[:, INDEX["t"]]
    d = res.scenario.path.distance_to(rows[t > 15.0, INDEX["x"] : INDEX["z"] + 1])
    assert d.max() < 0.5e-3  # back on the path
    assert mode[-1] in (Mode.VIRTUAL, Mode.GOAL)


def test_a_push_the_drives_can_resist_keeps_tracking():
    res = _run(
        [
            {
                "start_s": 0.5,
                "end_s": 1.5,
                "frame": "tnb",
                "direction": [0, 0, 1],
                "magnitude_n": 100,
                "ramp_s": 0.05,
            }
        ],
        duration=2.0,
    )
    assert Mode.YIELDING not in res.rows[:, INDEX["mode"]]
    assert res.summary["max_path_error_mm"] < 5.0


def test_fast_oscillating_push():
    """±60 N along the tangent, flipping every 50 ms (10 Hz), with tremor."""
    pushes = [
        {
            "start_s": 0.3 + 0.1 * k,
            "end_s": 0.35 + 0.1 * k,
            "frame": "tnb",
            "direction": [1, 0.2, 0],
            "magnitude_n": 60,
            "ramp_s": 0.0,
            "tremor_n": 5,
        }
        for k in range(20)
    ]
    pushes += [
        {
            "start_s": 0.35 + 0.1 * k,
            "end_s": 0.4 + 0.1 * k,
            "frame": "tnb",
            "direction": [-1, 0.2, 0],
            "magnitude_n": 60,
            "ramp_s": 0.0,
        }
        for k in range(20)
    ]
    res = _run(pushes, duration=2.5)
    # 120 N steps ten times a second shake it, but it stays within a millimetre or so
    assert res.summary["rmse_path_mm"] < 1.5
    assert res.summary["max_path_error_mm"] < 5.0


def test_pushing_past_the_start_and_the_goal():
    # 80 N (the mouse spring's default clamp) backward at s = 0 for 1 s, then forward
    # all the way and on past the goal
    pushes = [
        {"start_s": 0.3, "end_s": 1.3, "frame": "tnb", "direction": [-1, 0, 0], "magnitude_n": 80},
        {"start_s": 1.5, "end_s": 9.0, "frame": "tnb", "direction": [1, 0, 0], "magnitude_n": 80},
    ]
    res = _run(pushes, duration=9.5, f_v=0.0, path="paper-line")
    rows = res.rows
    t, s = rows[:, INDEX["t"]], rows[:, INDEX["s"]]
    assert s[(t > 0.3) & (t < 1.3)].max() == 0.0  # held at the start
    assert s[-1] == 1.0  # held at the goal
    assert res.summary["max_path_error_mm"] < 2.0
