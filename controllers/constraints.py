"""Constraint awareness: slow down smoothly before joint limits, singularities, workspace limits.

From the authors' earlier work (ref. [23] of the paper): the admittance's damping is raised
(its DC gain scaled by a factor in [0, 1]) as the robot approaches a constraint, so it stops
before the limit; motion away from the limit is never held back, so the human can always
retract along the path. The factor is computed separately for motion along +t and −t:
for a unit speed along ±t the joint rates are q̇ = J⁺ [±t; 0]; a joint counts only if that
rate drives it toward its nearer limit, a singularity only if the motion lowers the smallest
singular value of J, the reach and floor limits only if the motion heads toward them.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from controllers.kernels import dls_rates, sigma_min
from controllers.params import ConstraintParams


def smoothstep(x: float) -> float:
    """0 for x ≤ 0, 1 for x ≥ 1, C¹ cubic between."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    return x * x * (3.0 - 2.0 * x)


def _ramp(margin: float, stop: float, zone: float) -> float:
    return smoothstep((margin - stop) / (zone - stop))


class ConstraintMonitor:
    """Pure function object: (q, J, geometry) → (gain_fwd, gain_bwd, reason)."""

    def __init__(
        self,
        q_lower: np.ndarray,
        q_upper: np.ndarray,
        reach_max: float,
        params: ConstraintParams | None = None,
    ) -> None:
        """Args:
        q_lower, q_upper: (6,) joint limits [rad].
        reach_max: distance shoulder → wrist centre at full extension [m].
        """
        self.q_lower = np.asarray(q_lower, dtype=float)
        self.q_upper = np.asarray(q_upper, dtype=float)
        self.reach_max = float(reach_max)
        self.params = params or ConstraintParams()
        self.reason = ""
        self._twist = np.zeros(6)
        self._dq_dir = np.zeros(6)

    def set_params(self, params: ConstraintParams) -> None:
        self.params = params

    def joint_factor(self, q: np.ndarray, dq_dir: np.ndarray) -> tuple[float, int]:
        """Factor for moving with joint direction dq_dir (6,); and the limiting joint (or -1)."""
        p = self.params
        best, which = 1.0, -1
        for i in range(6):
            rate = dq_dir[i]
            if abs(rate) < 1e-9:
                continue
            margin = self.q_upper[i] - q[i] if rate > 0 else q[i] - self.q_lower[i]
            k = _ramp(margin, p.joint_stop, p.joint_zone)
            if k < best:
                best, which = k, i
        return best, which

    def singular_factor(self, sv_now: float, sv_next: float) -> float:
        """Factor given σ_min(J) now and after a small step in the motion direction."""
        if sv_next >= sv_now:
            return 1.0
        p = self.params
        return _ramp(sv_now, p.sing_stop, p.sing_zone)

    def reach_factor(self, p_shoulder: np.ndarray, p_wrist: np.ndarray, d: np.ndarray) -> float:
        arm = p_wrist - p_shoulder
        dist = float(np.linalg.norm(arm))
        if dist < 1e-9 or float(arm @ d) <= 0.0:
            return 1.0
        p = self.params
        return _ramp(self.reach_max - dist, p.reach_stop, p.reach_zone)

    def floor_factor(self, z_tcp: float, dz: float) -> float:
        if dz >= 0.0:
            return 1.0
        p = self.params
        return _ramp(z_tcp - p.floor_z, 0.0, p.floor_zone)

    def gains(
        self,
        q: np.ndarray,
        J: np.ndarray,
        tangent: np.ndarray,
        p_tcp: np.ndarray,
        p_shoulder: np.ndarray,
        p_wrist: np.ndarray,
        jacobian: Callable[[np.ndarray], np.ndarray],
    ) -> tuple[float, float]:
        """(gain_fwd, gain_bwd) for motion along +t / −t; sets ``reason`` when < 1.

        Args:
            q: (6,) joint angles [rad]; J: (6, 6) TCP Jacobian at q.
            tangent: (3,) unit path tangent in the base frame.
            p_tcp, p_shoulder, p_wrist: (3,) positions in the base frame [m].
            jacobian: q → (6, 6) Jacobian, evaluated a small step ahead for the singularity
                trend.
        """
        sv_now = float(sigma_min(J))
        self._twist[:3] = tangent
        dq_fwd = self._dq_dir
        dls_rates(J, self._twist, 1e-9, 6, dq_fwd)  # joint rates per unit speed along +t
        norm = float(np.sqrt(dq_fwd @ dq_fwd))
        # σ_min a small step (0.01 rad) ahead along +t; to first order −t sees the opposite trend
        sv_fwd = float(sigma_min(jacobian(q + (0.01 / max(norm, 1e-9)) * dq_fwd)))
        out = []
        reasons = []
        for sign in (1.0, -1.0):
            d = sign * tangent
            kj, joint = self.joint_factor(q, sign * dq_fwd)
            sv_next = sv_fwd if sign > 0 else 2.0 * sv_now - sv_fwd
            ks = self.singular_factor(sv_now, sv_next)
            kr = self.reach_factor(p_shoulder, p_wrist, d)
            kf = self.floor_factor(float(p_tcp[2]), float(d[2]))
            k = min(kj, ks, kr, kf)
            out.append(k)
            if k < 1.0:
                why = {
                    kj: f"joint {joint + 1} limit",
                    ks: "singularity",
                    kr: "reach limit",
                    kf: "floor",
                }[k]
                reasons.append(why)
        self.reason = ", ".join(sorted(set(reasons)))
        return out[0], out[1]
