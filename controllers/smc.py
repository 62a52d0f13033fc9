"""Modified sliding-mode control, the paper's inner loop, eqs. (3)-(7).

    σ   = q̃̇ + C1 q̃ + η                                   (3)
    τ   = C0 q̇ + G0 + F0 + M0 (q̈_d − C1 q̃̇ + Λ0 u1)        (4)
    u̇1  = −Λ1 u1 + η                                      (5)
    η̇   = −Λ0 u1 − Ks σ − ρ                               (6)
    ρ_i = sgn(σ_i) (d̄ + κ ‖q̈_d − C1 q̃̇ + Λ0 u1‖)          (7)

with q̃ = q − q_d. The switching term ρ reaches the torque only through the stable second-order
filter ü1 + Λ1 u̇1 + Λ0 u1 = −(Ks σ + ρ) (9), which is what suppresses chattering. The state
starts on the sliding surface: η(0) = −q̃̇(0) − C1 q̃(0), u1(0) = 0.
"""

from __future__ import annotations

import numpy as np

from controllers.inner_loop import InnerLoop, JointTarget
from controllers.kernels import smc_torque
from controllers.params import SMCParams


class ModifiedSMC(InnerLoop):
    """The paper's low-chattering SMC; integrates (5)-(6) with the control period."""

    name = "smc"

    def __init__(self, params: SMCParams | None = None) -> None:
        self.u1 = np.zeros(6)
        self.eta = np.zeros(6)
        self.sigma = np.zeros(6)
        self.set_params(params or SMCParams())

    def set_params(self, params: SMCParams) -> None:
        """Change gains; the integrator states are kept (the torque stays continuous when the
        gains themselves are ramped by the caller)."""
        self.params = params
        self.lambda0 = np.array(params.lambda0)
        self.lambda1 = np.array(params.lambda1)
        self.c1 = np.array(params.c1)
        self.ks = np.array(params.ks)

    def reset(self, q: np.ndarray, dq: np.ndarray, target: JointTarget) -> None:
        e = q - target.q
        de = dq - target.dq
        self.u1 = np.zeros(6)
        self.eta = -de - self.c1 * e  # on the sliding surface from the start
        self.sigma = de + self.c1 * e + self.eta  # = 0

    def torque(
        self,
        q: np.ndarray,
        dq: np.ndarray,
        target: JointTarget,
        M: np.ndarray,
        h: np.ndarray,
        f: np.ndarray,
        dt: float,
    ) -> np.ndarray:
        # (3)-(7) in one compiled call; (5)-(6) by semi-implicit Euler (η first, then u1).
        p = self.params
        tau = np.empty(6)
        smc_torque(
            q,
            target.q,
            dq,
            target.dq,
            target.ddq,
            M,
            h,
            f,
            self.lambda0,
            self.lambda1,
            self.c1,
            self.ks,
            p.dbar,
            p.kappa,
            self.u1,
            self.eta,
            self.sigma,
            dt,
            tau,
        )
        return tau
