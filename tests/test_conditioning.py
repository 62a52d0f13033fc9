"""F/T conditioning: tare, tool-load removal, frame rotation, filter; on the real plant too."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from app.realism import Realism
from controllers import Biquad, ConditioningParams, ForceConditioner

DT = 1e-3
G = np.array([0.0, 0.0, -9.81])


def _reading(R, mass, f_ext, bias, a=(0.0, 0.0, 0.0)):
    """Sensor model (force on the tool by the sensor, sensor frame): R^T (m (a − g) − f_ext)."""
    return R.T @ (mass * (np.asarray(a) - G) - f_ext) + bias


def test_tare_then_push_in_base_frame():
    rng = np.random.default_rng(4)
    R = pin.exp3(rng.normal(size=3))
    mass, bias = 0.9, np.array([0.8, -0.5, 1.2])
    cond = ForceConditioner(mass, DT, ConditioningParams(cutoff_hz=25.0, tare_s=0.1))
    for _ in range(100):
        out = cond.step(_reading(R, mass, np.zeros(3), bias), R, np.zeros(3))
        np.testing.assert_allclose(out, 0.0)
    assert cond.tared
    np.testing.assert_allclose(cond.bias, bias, atol=1e-12)
    push = np.array([10.0, -5.0, 3.0])
    R2 = pin.exp3(rng.normal(size=3))  # the tool has turned: weight now acts differently
    for _ in range(500):
        out = cond.step(_reading(R2, mass, push, bias), R2, np.zeros(3))
    np.testing.assert_allclose(out, push, atol=1e-6)


def test_biquad_dc_gain_and_cutoff():
    f = Biquad(25.0, DT, n=1)
    y = [f(np.ones(1))[0] for _ in range(2000)]
    assert y[-1] == pytest.approx(1.0, abs=1e-9)
    # -3 dB at the cutoff
    f.reset()
    t = np.arange(4000) * DT
    x = np.sin(2 * np.pi * 25.0 * t)
    out = np.array([f(np.array([xi]))[0] for xi in x])
    amp = np.max(np.abs(out[2000:]))
    assert amp == pytest.approx(1 / np.sqrt(2), rel=0.01)


def test_untouched_robot_reads_well_below_threshold():
    """Real plant with sensor noise and bias, robot at rest: |f_ext| ≪ f_th = 1.2 N."""
    from app.simulation import SimConfig, Simulation
    from paths import paper_helix

    sim = Simulation(paper_helix(), SimConfig(realism=Realism(seed=3)), record=True)
    sim.controller.outer.admittance.params = sim.controller.params.admittance
    # FAM: nobody pushes, f_v = 0 → robot holds still
    from dataclasses import replace

    params = sim.controller.params
    sim.controller.set_params(replace(params, admittance=replace(params.admittance, f_v=0.0)))
    sim.run(1.5)
    rows = sim.recorder.rows
    f = np.linalg.norm(rows[300:, 20:23], axis=1)  # after the 0.2 s tare
    assert f.max() < 0.3 * 1.2, f.max()
