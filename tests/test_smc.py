"""Modified SMC: eqs. (3)-(7) against an independent numpy implementation, σ(0) = 0, and the
closed-loop error of a double integrator against the filter's closed-form DC gain."""

from __future__ import annotations

import numpy as np
import pytest

from controllers import ControllerConfigError, JointTarget, ModifiedSMC, SMCParams


def _reference_smc(p: SMCParams, state, e, de, ddq_d, M, h, f, dt):
    """Eqs. (3)-(7) written out with numpy, semi-implicit Euler for (5)-(6)."""
    u1, eta = state
    l0, l1, c1, ks = (np.array(x) for x in (p.lambda0, p.lambda1, p.c1, p.ks))
    sigma = de + c1 * e + eta
    a = ddq_d - c1 * de + l0 * u1
    tau = h + f + M @ a
    rho = np.sign(sigma) * (p.dbar + p.kappa * np.linalg.norm(a))
    eta = eta + dt * (-l0 * u1 - ks * sigma - rho)
    u1 = u1 + dt * (-l1 * u1 + eta)
    return tau, (u1, eta), sigma


def test_torque_matches_reference_implementation():
    rng = np.random.default_rng(0)
    p = SMCParams()
    smc = ModifiedSMC(p)
    q0 = rng.normal(size=6)
    tgt = JointTarget(q0 + 1e-3 * rng.normal(size=6), 1e-2 * rng.normal(size=6), np.zeros(6))
    smc.reset(q0, np.zeros(6), tgt)
    state = (smc.u1.copy(), smc.eta.copy())
    for _ in range(200):
        q = q0 + 1e-3 * rng.normal(size=6)
        dq = 1e-2 * rng.normal(size=6)
        tgt = JointTarget(q0, np.zeros(6), rng.normal(size=6))
        A = rng.normal(size=(6, 6))
        M = A @ A.T + 6 * np.eye(6)
        h, f = rng.normal(size=6), rng.normal(size=6)
        tau = smc.torque(q, dq, tgt, M, h, f, 1e-3)
        tau_ref, state, sigma = _reference_smc(
            p, state, q - tgt.q, dq - tgt.dq, tgt.ddq, M, h, f, 1e-3
        )
        np.testing.assert_allclose(tau, tau_ref, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(smc.u1, state[0], rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(smc.eta, state[1], rtol=1e-12, atol=1e-15)
        np.testing.assert_allclose(smc.sigma, sigma, rtol=1e-12, atol=1e-15)


def test_reset_starts_on_the_sliding_surface():
    rng = np.random.default_rng(1)
    smc = ModifiedSMC()
    q, dq = rng.normal(size=6), rng.normal(size=6)
    tgt = JointTarget(q + 0.01 * rng.normal(size=6), dq + 0.1 * rng.normal(size=6), np.zeros(6))
    smc.reset(q, dq, tgt)
    # η(0) = −q̃̇(0) − C1 q̃(0)  ⇒  σ(0) = 0
    np.testing.assert_allclose(smc.sigma, 0.0, atol=1e-12)
    c1 = np.array(SMCParams().c1)
    np.testing.assert_allclose(smc.eta, -(dq - tgt.dq) - c1 * (q - tgt.q), atol=1e-15)


def test_constant_disturbance_gives_the_filter_dc_error():
    """Unit-inertia joints q̈ = τ + δ: on the sliding surface the error settles at
    q̃ = Λ1 δ / (Λ0 C1) (the DC gain of (s+Λ1)/((s+C1)(s²+Λ1 s+Λ0)))."""
    p = SMCParams(dbar=2.0, kappa=0.0)
    smc = ModifiedSMC(p)
    delta = np.array([0.5, -1.0, 1.5, 0.3, -0.7, 1.0])  # [rad/s^2], below dbar
    dt = 1e-4
    q, dq = np.zeros(6), np.zeros(6)
    tgt = JointTarget(np.zeros(6), np.zeros(6), np.zeros(6))
    smc.reset(q, dq, tgt)
    M, h, f = np.eye(6), np.zeros(6), np.zeros(6)
    for _ in range(int(2.0 / dt)):
        tau = smc.torque(q, dq, tgt, M, h, f, dt)
        dq = dq + dt * (tau + delta)
        q = q + dt * dq
    expected = np.array(p.lambda1) * delta / (np.array(p.lambda0) * np.array(p.c1))
    np.testing.assert_allclose(q, expected, rtol=0.02)
    np.testing.assert_allclose(smc.sigma, 0.0, atol=5e-4)


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"c1": (125, 65, 32, 190, 187, -1)}, "smc.c1"),
        ({"lambda0": (1, 2, 3)}, "smc.lambda0"),
        ({"ks": (90, 100, 100, 100, 100, float("nan"))}, "smc.ks"),
        ({"dbar": -1.0}, "smc.dbar"),
        ({"kappa": 1.0}, "smc.kappa"),
    ],
)
def test_invalid_gains_are_refused(kwargs, field):
    with pytest.raises(ControllerConfigError, match=field):
        SMCParams(**kwargs)


def test_table1_defaults():
    p = SMCParams()
    assert p.lambda0 == (1936, 3884, 8100, 1764, 6400, 4900)
    np.testing.assert_allclose(p.lambda1, np.sqrt(2) * np.array([44, 62, 90, 42, 80, 70]))
    assert p.c1 == (125, 65, 32, 190, 187, 275)
    assert p.ks == (90, 100, 100, 100, 100, 100)
    # Λ0 ≈ ω², Λ1 = √2 ω: each filter (9) has damping ratio ≈ 0.707 (joint 2's 3884 is not
    # 62² = 3844, as printed in the paper; kept as printed, ζ = 0.703)
    zeta = np.array(p.lambda1) / (2 * np.sqrt(p.lambda0))
    np.testing.assert_allclose(zeta, 1 / np.sqrt(2), rtol=0.006)
