"""Baseline inner loops on the same interface as the modified SMC.

- :class:`PDGravity`: τ = G0 + F0 − Kp q̃ − Kd q̃̇, with Kp, Kd scaled by the nominal joint
  inertia at the start pose (a tuned industrial PD).
- :class:`ComputedTorque`: τ = C0 q̇ + G0 + F0 + M0 (q̈_d − Kd q̃̇ − Kp q̃).
- :class:`FirstOrderSMC`: s = q̃̇ + λ q̃; τ = C0 q̇ + G0 + F0 + M0 (q̈_d − λ q̃̇ − k sgn(s)),
  or k sat(s/φ) with a boundary layer φ > 0.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from controllers.inner_loop import InnerLoop, JointTarget
from controllers.params import FOSMCParams, PDParams


class ComputedTorque(InnerLoop):
    """Inverse-dynamics PD on the nominal model."""

    name = "computed-torque"

    def __init__(self, params: PDParams | None = None) -> None:
        self.set_params(params or PDParams())

    def set_params(self, params: PDParams) -> None:
        self.params = params
        wn = np.array(params.wn)
        self.kp = wn**2
        self.kd = 2.0 * params.zeta * wn

    def reset(self, q: np.ndarray, dq: np.ndarray, target: JointTarget) -> None:
        pass

    def torque(self, q, dq, target, M, h, f, dt):  # type: ignore[no-untyped-def]
        e = q - target.q
        de = dq - target.dq
        return h + f + M @ (target.ddq - self.kd * de - self.kp * e)


class PDGravity(InnerLoop):
    """PD plus nominal gravity (and viscous friction) compensation."""

    name = "pd-gravity"

    def __init__(self, params: PDParams | None = None, inertia_diag: np.ndarray | None = None):
        self.inertia_diag = np.ones(6) if inertia_diag is None else np.asarray(inertia_diag)
        self.gravity_fn: Callable[[np.ndarray], np.ndarray] | None = None
        self.set_params(params or PDParams())

    def set_params(self, params: PDParams) -> None:
        self.params = params
        wn = np.array(params.wn)
        self.kp = self.inertia_diag * wn**2
        self.kd = self.inertia_diag * 2.0 * params.zeta * wn

    def reset(self, q: np.ndarray, dq: np.ndarray, target: JointTarget) -> None:
        pass

    def torque_with_gravity(self, q, dq, target, g, f):  # type: ignore[no-untyped-def]
        """τ (6,) given G0(q) (6,) explicitly."""
        return g + f - self.kp * (q - target.q) - self.kd * (dq - target.dq)

    def torque(self, q, dq, target, M, h, f, dt):  # type: ignore[no-untyped-def]
        if self.gravity_fn is None:
            raise RuntimeError("PDGravity needs gravity_fn (q -> G0(q)) set by its owner")
        return self.torque_with_gravity(q, dq, target, self.gravity_fn(q), f)


class FirstOrderSMC(InnerLoop):
    """Classic first-order SMC with sign (``phi`` = 0) or a boundary layer (``phi`` > 0)."""

    name = "fosmc"

    def __init__(self, params: FOSMCParams | None = None) -> None:
        self.set_params(params or FOSMCParams())

    def set_params(self, params: FOSMCParams) -> None:
        self.params = params
        self.lam = np.array(params.lam)
        self.k = np.array(params.k)

    def reset(self, q: np.ndarray, dq: np.ndarray, target: JointTarget) -> None:
        pass

    def torque(self, q, dq, target, M, h, f, dt):  # type: ignore[no-untyped-def]
        e = q - target.q
        de = dq - target.dq
        s = de + self.lam * e
        phi = self.params.phi
        switch = np.sign(s) if phi <= 0 else np.clip(s / phi, -1.0, 1.0)
        return h + f + M @ (target.ddq - self.lam * de - self.k * switch)
