"""Live gain changes are ramped: no torque jump when c_min or an SMC gain changes."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from app.scenario import load_scenario
from app.web import commands as cmd
from app.web.engine import SimEngine
from app.web.ramp import ParamRamp, blend_params
from controllers import ControllerParams


def test_blend_endpoints_and_midpoint() -> None:
    a = ControllerParams()
    b = dataclasses.replace(
        a,
        admittance=dataclasses.replace(a.admittance, c_min=500.0),
        smc=dataclasses.replace(a.smc, c1=(100.0,) * 6),
    )
    assert blend_params(a, b, 0.0) == a and blend_params(a, b, 1.0) == b
    mid = blend_params(a, b, 0.5)
    assert mid.admittance.c_min == 400.0
    assert mid.smc.c1[0] == pytest.approx(112.5)
    assert mid.pd is a.pd  # unchanged groups are reused


def test_ramp_steps() -> None:
    a = ControllerParams()
    b = dataclasses.replace(a, admittance=dataclasses.replace(a.admittance, c_min=400.0))
    r = ParamRamp(a, b, 4)
    vals = [r.next().admittance.c_min for _ in range(4)]
    assert vals == [325.0, 350.0, 375.0, 400.0] and r.done


def _max_torque_step(eng: SimEngine, n: int) -> float:
    taus = []
    for _ in range(n):
        eng.tick()
        taus.append(eng.sim.controller.tau.copy())
    return float(np.abs(np.diff(np.array(taus), axis=0)).max())


@pytest.mark.parametrize(
    "values",
    [
        {"admittance.c_min": 150},
        {"smc.c1": "60,30,16,95,95,140"},
        {"smc.lambda0": "3000,6000,12000,3000,9000,7000"},
    ],
)
def test_no_torque_jump_when_gains_change(values: dict) -> None:
    eng = SimEngine(load_scenario("helix-cvf"))
    for _ in range(1500):  # tare done, cruising along the helix
        eng.tick()
    baseline = _max_torque_step(eng, 300)
    eng.apply(cmd.SetSettings(values))
    during = _max_torque_step(eng, 400)
    assert during <= 2.0 * baseline + 0.05, (baseline, during)
