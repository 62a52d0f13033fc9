"""Joint reference from the task-space reference, eq. (16).

    q̇_d = J⁺(q) [ṙ_d + K (r_d − r)]                                        (16)

**Decision** (method.md): the paper's experiments hold the tool orientation constant, so the
default task is 6-D: rows 1-3 are eq. (16) for the TCP position, rows 4-6 the same law for the
orientation, ω = K_rot log(R_d Rᵀ) with R_d the orientation held. ``orientation="free"`` uses
the 3-D position task alone (minimum-norm joint rates; the wrist then drifts freely).
J⁺ is a damped least-squares inverse Jᵀ(J Jᵀ + λ² I)⁻¹ with a tiny λ², which equals J⁻¹ away
from singularities. q_d integrates q̇_d; q̈_d is its low-passed finite difference.

Beyond the paper, for a push the drives cannot resist (hundreds of newtons): the error feedback
is capped (``v_fb_max``, ``w_fb_max``), the joint rates too (``dq_max``), and q_d stays within
``q_lag_max`` of the measured angles. In normal operation the errors are a thousand times
below these caps, so eq. (16) holds exactly; an overpowered arm yields and then returns to the
path at a bounded speed instead of winding the reference up.
"""

from __future__ import annotations

import math

import numpy as np

from controllers.inner_loop import JointTarget
from controllers.kernels import reference_step
from controllers.params import ReferenceParams


class JointReference:
    """Integrates eq. (16); holds q_d, q̇_d, q̈_d as a :class:`JointTarget`."""

    def __init__(self, q0: np.ndarray, R_hold: np.ndarray, params: ReferenceParams | None = None):
        self.params = params or ReferenceParams()
        self.R_hold = np.array(R_hold, dtype=float)  # (3, 3) tool orientation held, base frame
        self.target = JointTarget(np.array(q0, dtype=float), np.zeros(6), np.zeros(6))
        self._dq_prev = np.zeros(6)
        self._gains = np.zeros(9)
        self._alpha_dt = -1.0
        self._alpha_params: ReferenceParams | None = None
        self.e_pos = np.zeros(3)  # r_d − r [m]
        self.e_rot = np.zeros(3)  # log(R_d Rᵀ) [rad]
        self.e_norm = 0.0  # |r_d − r| [m]

    def set_params(self, params: ReferenceParams) -> None:
        self.params = params

    def reset(self, q0: np.ndarray, R_hold: np.ndarray | None = None) -> None:
        if R_hold is not None:
            self.R_hold = np.array(R_hold, dtype=float)
        self.target = JointTarget(np.array(q0, dtype=float), np.zeros(6), np.zeros(6))
        self._dq_prev[:] = 0.0

    def step(
        self,
        q: np.ndarray,
        J: np.ndarray,
        p_tcp: np.ndarray,
        R_tcp: np.ndarray,
        r_d: np.ndarray,
        dr_d: np.ndarray,
        dt: float,
    ) -> JointTarget:
        """Advance q_d by one tick.

        Args:
            q: (6,) measured joint angles [rad] (q_d is kept within q_lag_max of them).
            J: (6, 6) TCP Jacobian at the measured q (world-aligned; rows linear, angular).
            p_tcp, R_tcp: measured TCP position (3,) [m] and orientation (3, 3), base frame.
            r_d, dr_d: desired TCP position (3,) [m] and velocity (3,) [m/s].
        """
        p = self.params
        tgt = self.target
        if dt != self._alpha_dt or p is not self._alpha_params:
            alpha = 1.0 - math.exp(-2.0 * math.pi * p.accel_filter_hz * dt)
            self._gains = np.array(
                [
                    p.k_pos,
                    p.k_rot,
                    p.damping,
                    alpha,
                    dt,
                    p.v_fb_max,
                    p.w_fb_max,
                    p.dq_max,
                    p.q_lag_max,
                ]
            )
            self._alpha_dt, self._alpha_params = dt, p
        self.e_norm = reference_step(
            J,
            q,
            p_tcp,
            R_tcp,
            r_d,
            dr_d,
            self.R_hold,
            self._gains,
            p.orientation == "fixed",
            tgt.q,
            tgt.dq,
            tgt.ddq,
            self._dq_prev,
            self.e_pos,
            self.e_rot,
        )
        return tgt
