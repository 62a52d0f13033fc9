"""Compiled kernels against straightforward numpy/Pinocchio implementations."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from controllers.kernels import cholesky_solve, dls_rates, log3, sigma_min, sym_eigvals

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
