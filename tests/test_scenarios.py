"""The paper's experiments, full length, with the default realism: the issue's numbers."""

from __future__ import annotations

import numpy as np
import pytest

from app.recorder import INDEX
from app.runner import make_config, run_scenario
from app.scenario import load_scenario

TABLE2_JOINT_MRAD = (0.4102, 0.4793, 2.9438, 0.7535, 4.5410, 2.0088)  # paper, real robot


@pytest.fixture(scope="module")
def helix_runs():
    out = {}
    for name in ("helix-fm", "helix-fam", "helix-cvf"):
        sc = load_scenario(name)
        out[name] = run_scenario(sc, make_config(sc))
    return out


@pytest.fixture(scope="module")
def linear_run():
    sc = load_scenario("linear")
    return run_scenario(sc, make_config(sc))


def test_helix_rmse_and_differences(helix_runs):
    rmse = {k: r.summary["rmse_path_mm"] for k, r in helix_runs.items()}
    for name, value in rmse.items():
        assert value <= 0.05, (name, value)
        assert helix_runs[name].summary["final_s"] == 1.0, name
    assert abs(rmse["helix-fm"] - rmse["helix-fam"]) <= 0.021
    assert abs(rmse["helix-fm"] - rmse["helix-cvf"]) <= 0.038


def test_helix_fam_holds_still_when_nobody_pushes(helix_runs):
    rows = helix_runs["helix-fam"].rows
    t, s = rows[:, INDEX["t"]], rows[:, INDEX["s"]]
    pause = (t > 8.1) & (t < 8.9)  # between the first and second push
    assert np.ptp(s[pause]) < 1e-4


def test_linear_test_numbers(linear_run):
    s = linear_run.summary
    assert all(v <= 0.1 for v in s["rmse_cart_mm"]), s["rmse_cart_mm"]
    for j, (ours, paper) in enumerate(zip(s["rmse_joint_mrad"], TABLE2_JOINT_MRAD, strict=True)):
        assert ours < paper, (j + 1, ours, paper)
    assert max(s["s_change_in_z_pushes"]) < 0.002, s["s_change_in_z_pushes"]
    region2 = s["regions"][1]
    assert region2["s_min"] == 0.0  # pushed back to the start
    assert s["final_s"] == 1.0


@pytest.mark.parametrize("name", ["linear", "helix-fm", "helix-fam", "helix-cvf"])
def test_no_commanded_speed_above_top_speed(name, helix_runs, linear_run):
    run = linear_run if name == "linear" else helix_runs[name]
    top = run.config.params.admittance.top_speed
    assert run.summary["max_speed_mps"] <= top + 1e-12
