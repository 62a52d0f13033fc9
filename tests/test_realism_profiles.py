"""Realism profiles and the hardware effects, each checked on its own against independent math.

Latency: a torque step reaches qacc exactly N ticks later. Elasticity: a static rotor torque
τ = G(q) (Pinocchio) leaves the spring deflected by τ/k (MuJoCo state), the link-side natural
frequency of one joint with its motor held matches √(k/J) with J from MuJoCo's mass matrix,
and the encoders read the motor side. Calibration error: the true TCP equals the nominal FK
at the offset angles, and a longer link moves the TCP by that length along the link (Pinocchio
frame). Tool mass error: the conditioner's residual is Δm (I − R_B R_Aᵀ)(−g).
"""

from __future__ import annotations

from dataclasses import replace

import mujoco
import numpy as np
import pytest

from app.plant import Plant
from app.plant_hardware import HardwarePlant, make_plant
from app.realism import IDEAL, Realism, RealismError
from app.realism_profiles import DEFAULT, HARDWARE, describe, profile
from app.runner import make_config
from app.scenario import load_scenario
from app.settings import SettingError, apply_overrides
from app.simulation import Simulation, build_nominal_model
from controllers import ControllerParams
from controllers.conditioning import GRAVITY, ForceConditioner

RIGID = replace(IDEAL, profile="test")


# -- profiles ---------------------------------------------------------------------------
def test_profiles_resolve_and_name_themselves() -> None:
    assert profile("default") == Realism()
    assert profile("ideal") == IDEAL and IDEAL.ft_noise_n == 0 and not IDEAL.coulomb_friction
    hw = profile("hardware", seed=4)
    assert hw.seed == 4 and hw.profile == "hardware" and hw.hardware_effects
    assert not Realism().hardware_effects and not IDEAL.hardware_effects
    with pytest.raises(RealismError, match="unknown profile"):
        profile("nope")


def test_set_overrides_apply_after_the_profile() -> None:
    sc = load_scenario("helix-cvf")
    cfg = make_config(sc, profile_name="hardware", overrides={"realism.ft_noise_n": "0.5"})
    assert cfg.realism.ft_noise_n == 0.5
    assert cfg.realism.latency_ticks_act == HARDWARE.latency_ticks_act
    assert describe(cfg.realism)["changed"] == ["ft_noise_n"]
    assert describe(cfg.realism)["profile"] == "hardware"
    # realism.profile as a --set key (scenario files, the browser) switches, keeping the seed
    _, r = apply_overrides(ControllerParams(), Realism(seed=3), {"realism.profile": "ideal"})
    assert r == replace(IDEAL, seed=3)
    with pytest.raises(SettingError, match=r"realism\.profile 'x'"):
        apply_overrides(ControllerParams(), Realism(), {"realism.profile": "x"})


def test_a_scenario_file_may_name_a_profile() -> None:
    from app.scenario import parse_scenario

    text = (
        '{"format": "guidesim-scenario", "version": 1, "name": "t", "path": "paper-helix", '
        '"duration_s": 1, "set": {"realism.profile": "hardware", "realism.ft_noise_n": 0.3}}'
    )
    sc = parse_scenario(text)
    cfg = make_config(sc)
    assert cfg.realism.profile == "hardware" and cfg.realism.ft_noise_n == 0.3
    assert make_config(sc, profile_name="ideal").realism.profile == "ideal"  # --realism wins
    bad = parse_scenario(text.replace('"hardware"', '"zzz"'))
    with pytest.raises(SettingError, match=r"realism\.profile 'zzz'"):
        make_config(bad)


def test_default_path_is_untouched() -> None:
    """Hardware effects off: the plain Plant, no controller-view log (no extra work)."""
    sim = Simulation(load_scenario("helix-cvf").path, make_config(load_scenario("helix-cvf")))
    assert type(sim.plant) is Plant and sim.view is None and sim.plant.substeps == 1
    assert make_config(load_scenario("linear")).realism == DEFAULT


# -- latency ----------------------------------------------------------------------------
def _first_change(realism: Realism, k0: int, n: int = 12) -> int:
    """Index of the first step whose qacc differs between a torque step at k0 and none."""
    a, b = make_plant(realism), make_plant(realism)
    hold = np.zeros(6)
    step = np.array([0.0, 0.0, 0.0, 2.0, 0.0, 0.0])
    for k in range(n):
        a.step(hold)
        b.step(hold + (step if k >= k0 else 0.0))
        if not np.allclose(a.data.qacc, b.data.qacc, rtol=0, atol=1e-12):
            return k
    return -1


@pytest.mark.parametrize("n", [0, 1, 3])
def test_torque_reaches_qacc_n_ticks_late(n: int) -> None:
    assert _first_change(replace(RIGID, latency_ticks_act=n), k0=4) == 4 + n


def test_measurements_arrive_n_ticks_late() -> None:
    p = make_plant(replace(RIGID, latency_ticks_sense=2))
    truth = []
    readings = []
    for _ in range(8):
        readings.append(p.read_encoders())
        truth.append(p.q_true.copy())
        p.step(np.zeros(6))  # the arm falls: every tick's angles differ
    res = RIGID.encoder_resolution
    for k in range(2, 8):
        assert np.allclose(readings[k], truth[k - 2], atol=res)
        assert not np.allclose(readings[k], truth[k], atol=res)


# -- elasticity -------------------------------------------------------------------------
ELASTIC = replace(
    RIGID,
    joint_stiffness_nm_rad=(7.8e4, 7.8e4, 3.4e4, 1.1e4, 1.1e4, 4.7e3),
    joint_damping_nms_rad=(80.0, 80.0, 40.0, 10.0, 10.0, 5.0),
)


def test_static_torque_deflects_the_spring_by_tau_over_k_and_encoders_read_the_motor() -> None:
    p = make_plant(ELASTIC)
    assert isinstance(p, HardwarePlant) and p.model.nq == 12
    q0 = p.q_true.copy()
    nominal = build_nominal_model(replace(RIGID, mass_error=0.0))
    tau = nominal.gravity(q0)  # Pinocchio: what holds the arm at q0
    p.data.qpos[6:12] = q0  # start undeflected: the springs must find the deflection
    mujoco.mj_forward(p.model, p.data)
    for _ in range(3000):  # a weak link-side PD keeps the arm from drifting off q0
        p.step(tau + 200.0 * (q0 - p.q_true) - 20.0 * p.data.qvel[:6])
    k = np.array(ELASTIC.joint_stiffness_nm_rad)
    deflection = p.q_motor - p.q_true
    assert np.allclose(deflection, tau / k, rtol=2e-3, atol=1e-8)
    assert np.allclose(p.read_encoders(), p.q_motor, atol=ELASTIC.encoder_resolution)
    assert np.abs(p.read_encoders() - p.q_true)[1] > 1e-4  # joint 2 carries ~35 N m


def test_link_side_natural_frequency_is_sqrt_k_over_j() -> None:
    k6 = 200.0
    r = replace(
        ELASTIC,
        joint_stiffness_nm_rad=(*ELASTIC.joint_stiffness_nm_rad[:5], k6),
        joint_damping_nms_rad=(0.0,) * 6,
        rotor_inertia_kgm2=(1e4,) * 6,  # motors effectively held
    )
    p = make_plant(r)
    assert isinstance(p, HardwarePlant)
    hold = p.data.qfrc_bias[:6].copy()  # gravity at the start pose, held by the springs
    M = np.zeros((p.model.nv, p.model.nv))
    mujoco.mj_fullM(p.model, p.data, M)
    J6 = M[5, 5]  # link-side inertia about joint 6
    p.data.qvel[5] = 0.05  # a kick on link 6
    x = []
    for _ in range(1000):
        p.step(hold)
        x.append(p.q_true[5] - p.q_motor[5])
    x_arr = np.array(x) - np.mean(x)
    t = np.arange(len(x_arr)) * p.dt
    up = np.flatnonzero((x_arr[:-1] < 0) & (x_arr[1:] >= 0))
    tc = t[up] - x_arr[up] * p.dt / (x_arr[up + 1] - x_arr[up])  # interpolated crossings
    omega = 2 * np.pi / np.mean(np.diff(tc))
    assert omega == pytest.approx(np.sqrt(k6 / J6), rel=0.02)


def test_backlash_is_a_dead_band_of_the_spring() -> None:
    b = 2e-3
    r = replace(ELASTIC, backlash_rad=(b,) * 6)
    p = make_plant(r)
    assert isinstance(p, HardwarePlant)
    g = p.data.qfrc_bias[:6]
    k = np.array(r.joint_stiffness_nm_rad)
    loaded = np.abs(g) > 1.0
    assert np.allclose((p.q_motor - p.q_true)[loaded], (g / k + np.sign(g) * b / 2)[loaded])
    # inside the band the gear passes no torque: a motor turned by b/4 leaves qacc unchanged
    d = p.data
    d.qpos[9] = d.qpos[3]  # joint 4's gear at the middle of its band
    mujoco.mj_forward(p.model, d)
    acc0 = d.qacc[3]
    d.qpos[9] += b / 4  # still inside the band
    mujoco.mj_forward(p.model, d)
    assert d.qacc[3] == pytest.approx(acc0, abs=1e-9)
    d.qpos[9] += b / 2  # now b/4 beyond the band's edge: the spring pulls the link
    mujoco.mj_forward(p.model, d)
    assert abs(d.qacc[3] - acc0) > 1.0


# -- kinematic calibration error ---------------------------------------------------------
def test_joint_offsets_turn_the_true_arm() -> None:
    dq = np.array([3e-3, -2e-3, 1e-3, -4e-3, 2e-3, 1e-3])
    p = make_plant(replace(RIGID, joint_offset_error_rad=tuple(dq)))
    nominal = build_nominal_model(replace(RIGID, mass_error=0.0))
    q = p.q_true.copy()
    true_tcp = p.tcp_true.copy()
    assert np.linalg.norm(true_tcp - nominal.tcp_pose(q)[0]) > 1e-4
    assert np.allclose(true_tcp, nominal.tcp_pose(q + dq)[0], atol=1e-9)


def test_link_length_error_moves_the_tcp_along_the_link() -> None:
    dl = 1e-3
    p = make_plant(replace(RIGID, link_length_error_m=(0, 0, 0, 0, dl, 0)))
    nominal = build_nominal_model(replace(RIGID, mass_error=0.0))
    q = p.q_true.copy()
    nominal.update(q, np.zeros(6))
    R_link4 = nominal.data.oMi[4].rotation  # joint 5 sits 0.238 m along link4's x
    expected = nominal.tcp_pose(q)[0] + R_link4 @ np.array([dl, 0.0, 0.0])
    assert np.allclose(p.tcp_true, expected, atol=1e-9)


# -- tool model error -------------------------------------------------------------------
def _static_reading(plant: Plant, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """F/T reading of the arm held still at q, and R_base_ft from MuJoCo."""
    plant.reset(q)
    d = plant.data
    d.qfrc_applied[:6] = d.qfrc_bias[:6]  # hold it: qacc = 0, the sensor feels weight only
    mujoco.mj_forward(plant.model, d)
    from assets import FT_SITE

    sid = mujoco.mj_name2id(plant.model, mujoco.mjtObj.mjOBJ_SITE, FT_SITE)
    return plant.read_ft(), d.site_xmat[sid].reshape(3, 3).copy()


def test_tool_mass_error_leaves_a_residual_of_dm_times_g() -> None:
    dm = 0.05
    r = replace(RIGID, tool_mass_error_kg=dm, tool_com_error_m=(0.001, 0.0, -0.002))
    sc = load_scenario("helix-cvf")
    sim = Simulation(sc.path, make_config(sc, realism=r))
    nominal_mass, nominal_com = build_nominal_model(r).payload(["tool"])
    assert sim.tool_mass == pytest.approx(nominal_mass + dm)
    assert np.allclose(sim.tool_com_ft, nominal_com + np.array([0.001, 0.0, -0.002]))
    plant = sim.plant
    qa = plant.home.copy()
    qb = qa.copy()
    qb[4] -= np.pi / 2  # tool horizontal
    read_a, R_a = _static_reading(plant, qa)
    read_b, R_b = _static_reading(plant, qb)
    cond = ForceConditioner(sim.tool_mass, 0.001)
    while not cond.tared:
        cond.step(read_a, R_a, np.zeros(3))
    for _ in range(2000):  # the low-pass settles
        f = cond.step(read_b, R_b, np.zeros(3))
    expected = dm * (np.eye(3) - R_b @ R_a.T) @ (-GRAVITY)
    assert np.linalg.norm(expected) == pytest.approx(dm * 9.81 * np.sqrt(2), rel=1e-3)
    assert np.allclose(f, expected, atol=1e-6)


# -- the calibration targets -------------------------------------------------------------
@pytest.fixture(scope="module")
def hardware_check() -> tuple[str, bool, bool]:
    from app.calibrate_hardware import check

    return check(HARDWARE, jobs=2)


@pytest.mark.slow
def test_hardware_linear_lands_within_table_2(hardware_check: tuple[str, bool, bool]) -> None:
    """Every Table 2 value within 0.5x-2x (the calibration's own target)."""
    text, ok2, _ = hardware_check
    assert ok2, text


@pytest.mark.slow
@pytest.mark.xfail(
    strict=True,
    reason="known gap: under hardware the helix-FAM pushes bend the gears (joints 3 and 5 "
    "most), which the encoders do not see, so |FM - FAM| of the true path is 2.5x the paper's "
    "(python -m app.hardware_effects; routes tried: python -m app.hardware_sensitivity; "
    "assets/ra605/README.md, hardware profile)",
)
def test_hardware_helix_lands_within_table_3(hardware_check: tuple[str, bool, bool]) -> None:
    """|FM - FAM| and |FM - CVF| within 0.5x-2x (a check: the helix was not calibrated on)."""
    text, _, ok3 = hardware_check
    assert ok3, text


# -- where users pick a profile ------------------------------------------------------------
def test_browser_profile_setting_rebuilds_the_plant() -> None:
    """The Realism folder's dropdown sends realism.profile; the sim thread rebuilds."""
    from app.web import commands as cmd
    from app.web.engine import SimEngine

    eng = SimEngine(load_scenario("helix-cvf"))
    assert type(eng.sim.plant) is Plant
    eng.apply(cmd.SetSettings({"realism.profile": "hardware"}))
    assert isinstance(eng.sim.plant, HardwarePlant) and eng.realism == HARDWARE
    for _ in range(50):
        eng.tick()
    # the viewer draws the plain scene; the rotor bodies come after the arm's
    assert eng.sim.plant.visual_model.nbody < eng.sim.plant.model.nbody
    eng.apply(cmd.SetSettings({"realism.profile": "nope"}))
    refused = [e for e in iter(lambda: eng.outbox.get() if not eng.outbox.empty() else None, None)]
    assert any(isinstance(e, cmd.Refused) and "unknown profile" in e.message for e in refused)
    assert eng.realism == HARDWARE


def test_report_experiments_carry_the_profile() -> None:
    from app.report.experiments import make_plan

    plan = make_plan(quick=True, realism="hardware")
    assert plan.linear.realism == "hardware" and "realism-hardware" in plan.linear.key
    assert "--realism hardware" in plan.linear.command("linear")
    assert make_plan(quick=True).linear.realism == "default"


def test_hardware_rows_are_one_instant() -> None:
    """With 4 MuJoCo steps per period, a row's x y z is still the true TCP of its q (the
    period's start), computed here from the plant's kinematics alone."""
    from app.calibrate_hardware import _true_tcp
    from app.recorder import INDEX

    sc = load_scenario("helix-cvf")
    sim = Simulation(sc.path, make_config(sc, profile_name="hardware"), sc.schedule(0))
    sim.run(0.5)
    assert sim.recorder is not None and sim.plant.substeps > 1
    rows = sim.recorder.rows
    q = rows[:, INDEX["q1"] : INDEX["q6"] + 1]
    xyz = rows[:, INDEX["x"] : INDEX["z"] + 1]
    assert np.abs(_true_tcp(HARDWARE, q) - xyz).max() <= 1e-9
    assert rows[0, INDEX["t"]] == 0.0
