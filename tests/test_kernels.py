"""Compiled kernels against straightforward numpy/Pinocchio implementations."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from controllers.kernels import (
    cholesky_solve,
    difference_quotient,
    dls_rates,
    finish_dynamics,
    log3,
    sigma_min,
    sym_eigvals,
)

RNG = np.random.default_rng(5)


@pytest.mark.parametrize("angle", [0.0, 1e-8, 1e-3, 0.5, 2.0, 3.0, np.pi - 1e-6, np.pi])
def test_log3_matches_pinocchio(angle):
    for _ in range(20):
        axis = RNG.normal(size=3)
        w = angle * axis / np.linalg.norm(axis)
        R = pin.exp3(w)
        out = np.zeros(3)
        log3(R, out)
        ref = pin.log3(R)
        if angle > np.pi - 1e-3:  # ±w are the same rotation at π
            assert np.allclose(out, ref, atol=1e-5) or np.allclose(out, -ref, atol=1e-5)
        else:
            np.testing.assert_allclose(out, ref, atol=1e-9)


def test_cholesky_and_dls_match_numpy():
    for _ in range(50):
        J = RNG.normal(size=(6, 6))
        twist = RNG.normal(size=6)
        A = J @ J.T + 1e-3 * np.eye(6)
        np.testing.assert_allclose(
            cholesky_solve(A, twist, 6), np.linalg.solve(A, twist), rtol=1e-8, atol=1e-10
        )
        out = np.zeros(6)
        dls_rates(J, twist, 1e-3, 6, out)
        np.testing.assert_allclose(out, J.T @ np.linalg.solve(A, twist), rtol=1e-8, atol=1e-10)
        dls_rates(J, twist, 1e-3, 3, out)
        Jp = J[:3]
        ref = Jp.T @ np.linalg.solve(Jp @ Jp.T + 1e-3 * np.eye(3), twist[:3])
        np.testing.assert_allclose(out, ref, rtol=1e-8, atol=1e-10)


def test_sigma_min_and_eigenvalues_match_numpy():
    for _ in range(50):
        J = RNG.normal(size=(6, 6))
        assert sigma_min(J) == pytest.approx(np.linalg.svd(J, compute_uv=False)[-1], rel=1e-8)
        A = J + J.T
        np.testing.assert_allclose(np.sort(sym_eigvals(A, 6)), np.linalg.eigvalsh(A), atol=1e-9)


def test_finish_dynamics_symmetrizes_and_writes_friction():
    upper = np.triu(RNG.normal(size=(6, 6)))
    M = upper.copy()
    b0, fc0, dq = RNG.uniform(0.1, 2, 6), RNG.uniform(0.1, 5, 6), RNG.normal(scale=0.05, size=6)
    f = np.full(6, np.nan)
    finish_dynamics(M, b0, fc0, 0.02, dq, f)
    np.testing.assert_array_equal(M, upper + np.triu(upper, 1).T)
    np.testing.assert_allclose(f, b0 * dq + fc0 * np.tanh(dq / 0.02), rtol=1e-14)


def test_difference_quotient_and_shift():
    x, prev = RNG.normal(size=3), RNG.normal(size=3)
    expected = (x - prev) / 1e-3
    out = np.zeros(3)
    difference_quotient(x, prev, 1e-3, out)
    np.testing.assert_array_equal(out, expected)
    np.testing.assert_array_equal(prev, x)
