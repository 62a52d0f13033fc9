"""The sim thread's side of the GUI: commands applied between ticks, refusals, ramps."""

from __future__ import annotations

import math
import queue

import numpy as np
import pytest

from app.scenario import load_scenario
from app.web import commands as cmd
from app.web.engine import SimEngine


@pytest.fixture
def engine() -> SimEngine:
    eng = SimEngine(load_scenario("helix-cvf"))
    for _ in range(300):  # past the F/T tare, moving along the helix
        eng.tick()
    return eng


def events(eng: SimEngine) -> list[cmd.Event]:
    out = []
    while True:
        try:
            out.append(eng.outbox.get_nowait())
        except queue.Empty:
            return out


def test_queue_applied_in_order_between_ticks(engine: SimEngine) -> None:
    q: queue.SimpleQueue[cmd.Command] = queue.SimpleQueue()
    q.put(cmd.SetSettings({"admittance.c_min": 400}))
    q.put(cmd.SetSettings({"admittance.c_min": 450}))
    q.put(cmd.Pause())
    q.put(cmd.SetSpeed(0.25))
    assert engine.drain(q) == 4
    assert engine.params.admittance.c_min == 450.0
    assert not engine.playing and engine.speed == 0.25
    ticks = engine.total_ticks
    engine.apply(cmd.Step(20))
    assert engine.total_ticks == ticks + 20


def test_settings_reach_the_controller_after_the_ramp(engine: SimEngine) -> None:
    engine.apply(cmd.SetSettings({"admittance.f_v": 25, "smc.dbar": 3.0}))
    assert engine.sim.controller.params.admittance.f_v == 40.0  # not before the next tick
    for _ in range(250):
        engine.tick()
    p = engine.sim.controller.params
    assert p.admittance.f_v == 25.0 and p.smc.dbar == 3.0
    assert engine.ramp is None


@pytest.mark.parametrize(
    "values",
    [
        {"admittance.c_min": 2000},  # c_min > c_max
        {"admittance.tau": 0},  # m/c <= 0
        {"admittance.tau": -0.01},
        {"smc.ks": "90,100,-1,100,100,100"},  # a negative gain
        {"smc.c1": "1,2,3"},  # wrong length
        {"smc.dbar": "nan"},  # non-finite
        {"reference.k_pos": "inf"},
        {"admittance.f_bar": 400},  # top speed above the ISO/TS 15066 limit
        {"realism.mass_error": -0.1},
        {"admittance.nonsense": 1},
    ],
)
def test_invalid_values_refused_previous_kept(engine: SimEngine, values: dict) -> None:
    before = engine.params, engine.realism, engine.sim.controller.params
    engine.apply(cmd.SetSettings(values, client_id=7))
    for _ in range(10):
        engine.tick()
    assert (engine.params, engine.realism, engine.sim.controller.params) == before
    evs = events(engine)
    assert len(evs) == 1 and isinstance(evs[0], cmd.Refused)
    assert evs[0].client_id == 7 and evs[0].keys == tuple(values)
    assert "\n" not in evs[0].message and evs[0].message


def test_setting_value_is_what_a_refused_widget_returns_to(engine: SimEngine) -> None:
    engine.apply(cmd.SetSettings({"admittance.c_min": 9999}))
    assert engine.setting_value("admittance.c_min") == 300.0
    assert engine.setting_value("realism.ft_noise_n") == 0.1


@pytest.mark.parametrize(
    "bad",
    [
        cmd.SetSpeed(0.0),
        cmd.SetSpeed(math.nan),
        cmd.SetInner("bogus"),
        cmd.LoadScenario("nope"),
        cmd.SetSpring(-1.0, 80.0),
        cmd.TimedForce((1e4, 0.0, 0.0), 1.0),
        cmd.TimedForce((10.0, 0.0, 0.0), -1.0),
    ],
)
def test_bad_commands_refused(engine: SimEngine, bad: cmd.Command) -> None:
    engine.apply(bad)
    evs = events(engine)
    assert len(evs) == 1 and isinstance(evs[0], cmd.Refused)
    engine.tick()  # the engine still runs


def test_realism_change_rebuilds_and_keeps_s(engine: SimEngine) -> None:
    s = engine.sim.controller.outer.s
    old_sim = engine.sim
    engine.apply(cmd.SetSettings({"realism.mass_error": 0.1, "realism.ft_noise_n": 0.3}))
    assert engine.sim is not old_sim
    assert engine.sim.config.realism.mass_error == 0.1
    assert engine.sim.controller.outer.s == pytest.approx(s)
    for _ in range(300):
        engine.tick()
    assert engine.last.err_mm < 5.0


def test_inner_switch_starts_from_present_state(engine: SimEngine) -> None:
    engine.apply(cmd.SetInner("computed-torque"))
    assert engine.sim.controller.inner_name == "computed-torque"
    for _ in range(200):
        engine.tick()
    snap = engine.snapshot()
    assert snap.inner == "computed-torque" and snap.err_mm < 5.0


def test_timed_force_pushes_then_stops(engine: SimEngine) -> None:
    engine.apply(cmd.SetSettings({"admittance.f_v": 0.0}))
    engine.apply(cmd.TimedForce((20.0, 0.0, 0.0), 0.5, "tnb"))
    s0 = engine.sim.controller.outer.s
    for _ in range(300):
        engine.tick()
    assert engine.sim.extra_push @ engine.sim.controller.outer.R_tnb[:, 0] > 15.0
    for _ in range(700):
        engine.tick()
    assert not engine.sim.extra_push.any()
    assert engine.sim.controller.outer.s > s0


def test_reset_and_demo(engine: SimEngine) -> None:
    engine.apply(cmd.PlayDemo())
    assert engine.demo and engine.sim.controller.outer.s == 0.0
    engine.apply(cmd.Reset())
    assert not engine.demo and engine.sim.time == 0.0


def test_load_scenario_changes_path_and_params(engine: SimEngine) -> None:
    engine.apply(cmd.LoadScenario("helix-fam"))
    assert engine.scenario.name == "helix-fam"
    assert engine.params.admittance.f_v == 0.0
    assert any(isinstance(e, cmd.SettingsChanged) for e in events(engine))
    assert np.isfinite(engine.snapshot().tcp).all()
