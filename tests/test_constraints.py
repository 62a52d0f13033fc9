"""Constraint awareness: the robot stops smoothly before a limit and retracts freely."""

from __future__ import annotations

import json

import numpy as np
import pinocchio as pin
import pytest

from app.recorder import INDEX
from app.runner import make_config, run_scenario
from app.scenario import parse_scenario
from assets import MODEL_XML
from controllers import (
    ConstraintMonitor,
    ConstraintParams,
    ControllerConfigError,
    NominalModel,
    smoothstep,
)
from controllers.dual_loop import DualLoopController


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


def _ramp_ref(margin, stop, zone):
    x = (margin - stop) / (zone - stop)
    return 0.0 if x <= 0.0 else 1.0 if x >= 1.0 else x * x * (3.0 - 2.0 * x)


def _sv_min_ref(J):
    return float(np.linalg.svd(J, compute_uv=False).min())


def _gains_ref(p, q_lower, q_upper, reach_max, q, J, tangent, p_tcp, p_sh, p_wr, jacobian):
    """The gains and reason, written out in plain numpy (SVD, solve): each direction's gain
    is the smallest factor, and the reason is the last of joint, singularity, reach, floor
    at that minimum."""
    sv_now = _sv_min_ref(J)
    twist = np.concatenate([tangent, np.zeros(3)])
    dq = J.T @ np.linalg.solve(J @ J.T + 1e-9 * np.eye(6), twist)  # J⁺ [t; 0], damped
    sv_fwd = _sv_min_ref(jacobian(q + 0.01 / max(np.linalg.norm(dq), 1e-9) * dq))
    arm = p_wr - p_sh
    out, reasons = [], []
    for sign in (1.0, -1.0):
        d, rates = sign * tangent, sign * dq
        kj, joint = 1.0, -1
        for i in range(6):
            if abs(rates[i]) >= 1e-9:
                margin = q_upper[i] - q[i] if rates[i] > 0 else q[i] - q_lower[i]
                k = _ramp_ref(margin, p.joint_stop, p.joint_zone)
                if k < kj:
                    kj, joint = k, i
        sv_next = sv_fwd if sign > 0 else 2.0 * sv_now - sv_fwd
        ks = 1.0 if sv_next >= sv_now else _ramp_ref(sv_now, p.sing_stop, p.sing_zone)
        dist = np.linalg.norm(arm)
        if dist < 1e-9 or arm @ d <= 0.0:
            kr = 1.0
        else:
            kr = _ramp_ref(reach_max - dist, p.reach_stop, p.reach_zone)
        kf = 1.0 if d[2] >= 0.0 else _ramp_ref(p_tcp[2] - p.floor_z, 0.0, p.floor_zone)
        k = min(kj, ks, kr, kf)
        out.append(k)
        if k < 1.0:
            named = [
                (kj, f"joint {joint + 1} limit"),
                (ks, "singularity"),
                (kr, "reach limit"),
                (kf, "floor"),
            ]
            reasons.append([why for v, why in named if v == k][-1])
    return out[0], out[1], ", ".join(sorted(set(reasons)))


@pytest.fixture(scope="module")
def model():
    return NominalModel(MODEL_XML)


def _samples(model, rng, n):
    """Joint angles [rad] inside the limits: uniform, and near a joint limit, the wrist
    singularity (q5 ≈ 0) and full extension (elbow singularity and reach limit)."""
    lo, hi = model.q_lower, model.q_upper
    mid, half = 0.5 * (lo + hi), 0.5 * (hi - lo)
    zone = ConstraintParams().joint_zone
    # q3 of the straight arm: the largest shoulder → wrist distance
    data = model.model.createData()
    q = mid.copy()
    grid = np.linspace(lo[2], hi[2], 721)
    dist = []
    for q3 in grid:
        q[2] = q3
        pin.forwardKinematics(model.model, data, q)
        dist.append(np.linalg.norm(data.oMi[5].translation - data.oMi[2].translation))
    q3_straight = grid[int(np.argmax(dist))]
    for k in range(n):
        q = mid + rng.uniform(-0.8, 0.8, 6) * half
        kind = k % 4
        if kind == 1:  # one or two joints near a limit, some inside the stop margin
            for i in rng.choice(6, size=rng.integers(1, 3), replace=False):
                margin = rng.uniform(0.0, 1.3 * zone)
                q[i] = hi[i] - margin if rng.random() < 0.5 else lo[i] + margin
        elif kind == 2:  # wrist singularity
            q[4] = rng.uniform(-0.15, 0.15)
        elif kind == 3:  # straight arm
            q[2] = np.clip(q3_straight + rng.uniform(-0.25, 0.25), lo[2], hi[2])
        yield q


def _tangents(rng, n):
    """Unit tangents (3,): random, horizontal (t_z = 0 exactly) and vertical."""
    for k in range(n):
        t = rng.normal(size=3)
        if k % 5 == 3:
            t[2] = 0.0
        elif k % 5 == 4:
            t = np.array([0.0, 0.0, rng.choice([-1.0, 1.0])])
        yield t / np.linalg.norm(t)


@pytest.mark.parametrize(
    "params",
    [ConstraintParams(), ConstraintParams(sing_zone=0.15, reach_zone=0.1, floor_zone=0.2)],
)
def test_gains_match_a_reference_computation(model, params):
    """Many random states, with a fixed seed: the gains to 1e-12 and the same reason as a
    plain numpy computation, including at joint limits, singularities, reach and floor."""
    rng = np.random.default_rng(20240605)
    n = 800
    reach_max = DualLoopController._reach_max(model)
    mon = ConstraintMonitor(model.q_lower, model.q_upper, reach_max)
    mon.set_params(params)
    calls = []

    def jacobian(q):
        calls.append(q.copy())
        return model.tcp_jacobian(q)

    seen = {"joint": 0, "singularity": 0, "reach limit": 0, "floor": 0, ", ": 0, "": 0}
    looked_ahead = 0
    for q, t in zip(_samples(model, rng, n), _tangents(rng, n), strict=True):
        model.update(q, np.zeros(6))
        data = model.data
        p_tcp = model.p_base_tcp.copy()
        if rng.random() < 0.3:  # a TCP height in and around the floor zone
            p_tcp[2] = params.floor_z + rng.uniform(-0.01, 1.2 * params.floor_zone)
        # the reach limit moved so that the arm is in and around its zone
        dist = np.linalg.norm(data.oMi[5].translation - data.oMi[2].translation)
        mon.reach_max = dist + rng.uniform(0.0, 1.3 * params.reach_zone)
        if rng.random() < 0.3:
            mon.reach_max = reach_max
        args = (q, model.J, t, p_tcp, data.oMi[2].translation, data.oMi[5].translation)
        calls.clear()
        g_fwd, g_bwd = mon.gains(*args, jacobian)
        looked_ahead += bool(calls)
        ref_fwd, ref_bwd, ref_reason = _gains_ref(
            params, model.q_lower, model.q_upper, mon.reach_max, *args, model.tcp_jacobian
        )
        assert g_fwd == pytest.approx(ref_fwd, abs=1e-12, rel=0)
        assert g_bwd == pytest.approx(ref_bwd, abs=1e-12, rel=0)
        assert mon.reason == ref_reason
        if _sv_min_ref(model.J) < params.sing_zone:
            assert len(calls) == 1  # the look-ahead is needed (and then only once)
        for key in seen:
            seen[key] += key in ref_reason if key else ref_reason == ""
    assert looked_ahead > 50
    # every constraint, two at once and none, often enough
    assert min(seen.values()) > 5 and min(v for key, v in seen.items() if key) > 50, seen


def test_factor_methods_match_the_ramps():
    p = ConstraintParams()
    mon = ConstraintMonitor(-np.ones(6), np.ones(6), reach_max=0.8)
    rng = np.random.default_rng(7)
    for _ in range(200):
        sv_now, sv_next = rng.uniform(0.0, 0.12, 2)
        k = 1.0 if sv_next >= sv_now else _ramp_ref(sv_now, p.sing_stop, p.sing_zone)
        assert mon.singular_factor(sv_now, sv_next) == pytest.approx(k, abs=1e-14)
        sh, wr, d = rng.normal(size=3), rng.normal(size=3), rng.normal(size=3)
        wr = sh + (wr / np.linalg.norm(wr)) * rng.uniform(0.7, 0.81)
        dist = np.linalg.norm(wr - sh)
        k = 1.0 if (wr - sh) @ d <= 0 else _ramp_ref(0.8 - dist, p.reach_stop, p.reach_zone)
        assert mon.reach_factor(sh, wr, d) == pytest.approx(k, abs=1e-14)
        z, dz = rng.uniform(0.0, 0.1), rng.normal()
        k = 1.0 if dz >= 0 else _ramp_ref(z - p.floor_z, 0.0, p.floor_zone)
        assert mon.floor_factor(z, dz) == pytest.approx(k, abs=1e-14)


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
