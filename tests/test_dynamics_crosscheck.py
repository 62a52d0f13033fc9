"""Pinocchio's nominal model against MuJoCo's, and its Jacobian against finite differences."""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from controllers import NominalModel
from controllers.nominal_model import LWA

TOL = 1e-9


def _random_states(mj_model, n, seed):
    rng = np.random.default_rng(seed)
    lo, hi = mj_model.jnt_range[:6, 0], mj_model.jnt_range[:6, 1]
    for _ in range(n):
        yield rng.uniform(lo, hi), rng.uniform(-2.0, 2.0, 6)


def test_mass_matrix_and_bias_match_mujoco(mj_model, exact_model: NominalModel):
    d = mujoco.MjData(mj_model)
    M_mj = np.zeros((mj_model.nv, mj_model.nv))
    for q, dq in _random_states(mj_model, 50, seed=1):
        d.qpos[:6], d.qvel[:6] = q, dq
        mujoco.mj_forward(mj_model, d)
        mujoco.mj_fullM(mj_model, d, M_mj)
        exact_model.update(q, dq)
        np.testing.assert_allclose(exact_model.M, M_mj[:6, :6], atol=TOL, rtol=0)
        np.testing.assert_allclose(exact_model.h, d.qfrc_bias[:6], atol=TOL, rtol=0)
        np.testing.assert_allclose(exact_model.gravity(q), _mj_gravity(mj_model, q), atol=TOL)


def _mj_gravity(mj_model, q):
    d = mujoco.MjData(mj_model)
    d.qpos[:6] = q
    mujoco.mj_forward(mj_model, d)
    return d.qfrc_bias[:6].copy()


def test_tcp_pose_and_jacobian_match_mujoco(mj_model, exact_model: NominalModel):
    d = mujoco.MjData(mj_model)
    sid = mj_model.site("tcp").id
    jacp, jacr = np.zeros((3, mj_model.nv)), np.zeros((3, mj_model.nv))
    for q, _ in _random_states(mj_model, 30, seed=2):
        d.qpos[:6] = q
        mujoco.mj_forward(mj_model, d)
        exact_model.update(q, np.zeros(6))
        np.testing.assert_allclose(exact_model.p_base_tcp, d.site_xpos[sid], atol=TOL)
        np.testing.assert_allclose(exact_model.R_base_tcp, d.site_xmat[sid].reshape(3, 3), atol=TOL)
        mujoco.mj_jacSite(mj_model, d, jacp, jacr, sid)
        np.testing.assert_allclose(exact_model.J[:3], jacp[:, :6], atol=TOL)
        np.testing.assert_allclose(exact_model.J[3:], jacr[:, :6], atol=TOL)


def test_jacobian_matches_finite_differences(exact_model: NominalModel, home_q):
    rng = np.random.default_rng(3)
    h = 1e-6
    for _ in range(10):
        q = home_q + rng.uniform(-0.3, 0.3, 6)
        J = exact_model.tcp_jacobian(q)
        _, R0 = exact_model.tcp_pose(q)
        for k in range(6):
            dq = np.zeros(6)
            dq[k] = h
            p1, R1 = exact_model.tcp_pose(q + dq)
            pm, Rm = exact_model.tcp_pose(q - dq)
            np.testing.assert_allclose((p1 - pm) / (2 * h), J[:3, k], atol=1e-7)
            # world-frame angular velocity: log(R1 R0^T) / h
            w = (pin.log3(R1 @ R0.T) - pin.log3(Rm @ R0.T)) / (2 * h)
            np.testing.assert_allclose(w, J[3:, k], atol=1e-7)


def test_mismatch_scales_masses(mj_model):
    from assets import MODEL_XML

    scale = np.array([1.1, 0.9, 1.2, 1.0, 0.8, 1.05])
    exact = NominalModel(MODEL_XML)
    off = NominalModel(MODEL_XML, link_scale=scale)
    for j in range(1, 7):
        assert off.model.inertias[j].mass == np.float64(exact.model.inertias[j].mass * scale[j - 1])
    q = mj_model.key("home").qpos[:6]
    assert not np.allclose(off.gravity(q), exact.gravity(q))


def test_frame_jacobian_reference_frame_is_world_aligned(exact_model: NominalModel, home_q):
    data = exact_model.model.createData()
    J_local = pin.computeFrameJacobian(
        exact_model.model, data, home_q, exact_model.tcp_id, pin.ReferenceFrame.LOCAL
    )
    J_lwa = pin.computeFrameJacobian(exact_model.model, data, home_q, exact_model.tcp_id, LWA)
    R = data.oMf[exact_model.tcp_id].rotation
    np.testing.assert_allclose(R @ J_local[:3], J_lwa[:3], atol=1e-12)


@pytest.mark.parametrize("ft_frame", ["ft_site", "link5"])
def test_update_gives_fresh_frame_poses(ft_frame, home_q):
    """update() must not reuse stale frame placements (TCP and F/T frames)."""
    from assets import MODEL_XML

    model = NominalModel(MODEL_XML, ft_frame=ft_frame)
    rng = np.random.default_rng(6)
    for _ in range(5):
        q = home_q + rng.uniform(-0.5, 0.5, 6)
        model.update(q, np.zeros(6))
        data = model.model.createData()
        pin.framesForwardKinematics(model.model, data, q)
        np.testing.assert_allclose(model.p_base_tcp, data.oMf[model.tcp_id].translation, atol=1e-12)
        np.testing.assert_allclose(model.R_base_ft, data.oMf[model.ft_id].rotation, atol=1e-12)
