"""Constraint awareness: slow down smoothly before joint limits, singularities, workspace limits.

From the authors' earlier work (ref. [23] of the paper): the admittance's damping is raised
(its DC gain scaled by a factor in [0, 1]) as the robot approaches a constraint, so it stops
before the limit; motion away from the limit is never held back, so the human can always
retract along the path. The factor is computed separately for motion along +t and −t:
for a unit speed along ±t the joint rates are q̇ = J⁺ [±t; 0]; a joint counts only if that
rate drives it toward its nearer limit, a singularity only if the motion lowers the smallest
singular value of J, the reach and floor limits only if the motion heads toward them.

The singularity trend needs σ_min of the Jacobian a small step ahead (one Pinocchio call);
it is evaluated only when σ_min(J) is inside the slowing zone, since above it the factor is
1 whatever the trend. Everything else is one compiled call (numba), like
:mod:`controllers.kernels`; the limiting constraint of each direction comes back as a small
integer code and ``reason`` is spelled out only when read.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from numba import njit

from controllers.kernels import dls_rates, sigma_min
from controllers.params import ConstraintParams

LOOK_AHEAD_STEP = 0.01  # joint-space step [rad] along +t for the singularity trend

# Codes of the limiting constraint of one direction (``JOINT + i`` for joint i, 0-based).
FREE, FLOOR, REACH, SINGULAR, JOINT = 0, 1, 2, 3, 4
LOOK_AHEAD = -1  # from _gains_kernel: σ_min a step ahead is needed, call _direction_gains


def smoothstep(x: float) -> float:
    """0 for x ≤ 0, 1 for x ≥ 1, C¹ cubic between."""
    if x <= 0.0:
        return 0.0
    if x >= 1.0:
        return 1.0
    return x * x * (3.0 - 2.0 * x)


_smoothstep = njit(cache=True)(smoothstep)  # the same function, compiled for the kernels


@njit(cache=True)
def _ramp(margin, stop, zone):  # pragma: no cover - compiled
    """Factor 0 at ``margin`` ≤ stop, 1 at ≥ zone, smoothstep between (same units)."""
    return _smoothstep((margin - stop) / (zone - stop))


# Everything the kernels read besides the state, packed in ``cfg`` (21,):
# q_lower (6,), q_upper (6,) [rad], reach_max [m], then the ConstraintParams limits.
_Q_LO, _Q_HI, _REACH_MAX = slice(0, 6), slice(6, 12), 12
_J_STOP, _J_ZONE, _S_STOP, _S_ZONE, _R_STOP, _R_ZONE, _FLOOR_Z, _F_ZONE = range(13, 21)


def _pack_params(p: ConstraintParams, cfg: np.ndarray) -> None:
    """Write the limits of ``p`` into cfg[13:21]."""
    cfg[13:21] = (
        p.joint_stop,
        p.joint_zone,
        p.sing_stop,
        p.sing_zone,
        p.reach_stop,
        p.reach_zone,
        p.floor_z,
        p.floor_zone,
    )


@njit(cache=True)
def _joint_factor(q, dq_dir, sign, q_lower, q_upper, stop, zone):  # pragma: no cover - compiled
    """(factor, limiting joint or -1) for joint rates sign·dq_dir (6,) [rad/s] at q (6,) [rad]."""
    best, which = 1.0, -1
    for i in range(6):
        rate = sign * dq_dir[i]
        if abs(rate) < 1e-9:
            continue
        margin = q_upper[i] - q[i] if rate > 0 else q[i] - q_lower[i]
        k = _ramp(margin, stop, zone)
        if k < best:
            best, which = k, i
    return best, which


@njit(cache=True)
def _singular_factor(sv_now, sv_next, stop, zone):  # pragma: no cover - compiled
    """Factor given σ_min(J) now and after a small step in the motion direction."""
    if sv_next >= sv_now:
        return 1.0
    return _ramp(sv_now, stop, zone)


@njit(cache=True)
def _reach_factor(
    p_shoulder, p_wrist, d, sign, reach_max, stop, zone
):  # pragma: no cover - compiled
    """Factor for TCP motion along sign·d (3,), base frame; positions (3,) [m]."""
    a0 = p_wrist[0] - p_shoulder[0]
    a1 = p_wrist[1] - p_shoulder[1]
    a2 = p_wrist[2] - p_shoulder[2]
    dist = math.sqrt(a0 * a0 + a1 * a1 + a2 * a2)
    heading = a0 * (sign * d[0]) + a1 * (sign * d[1]) + a2 * (sign * d[2])
    if dist < 1e-9 or heading <= 0.0:
        return 1.0
    return _ramp(reach_max - dist, stop, zone)


@njit(cache=True)
def _floor_factor(z_tcp, dz, floor_z, zone):  # pragma: no cover - compiled
    """Factor for a TCP at height z_tcp [m] moving with vertical rate dz (base frame)."""
    if dz >= 0.0:
        return 1.0
    return _ramp(z_tcp - floor_z, 0.0, zone)


@njit(cache=True)
def _direction_gain(
    q, dq_fwd, tangent, p_tcp, p_shoulder, p_wrist, cfg, sign, sv_now, sv_next
):  # pragma: no cover - compiled
    """(gain, code) for motion along sign·t (sign = ±1): the smallest of the four factors.

    sv_now, sv_next: σ_min of J at q and a small step ahead in this direction. When several
    factors share the minimum the code is the last of joint, singularity, reach, floor (the
    order in which the reason strings used to be looked up); FREE when the gain is 1.
    """
    kj, joint = _joint_factor(q, dq_fwd, sign, cfg[_Q_LO], cfg[_Q_HI], cfg[_J_STOP], cfg[_J_ZONE])
    ks = _singular_factor(sv_now, sv_next, cfg[_S_STOP], cfg[_S_ZONE])
    kr = _reach_factor(
        p_shoulder, p_wrist, tangent, sign, cfg[_REACH_MAX], cfg[_R_STOP], cfg[_R_ZONE]
    )
    kf = _floor_factor(p_tcp[2], sign * tangent[2], cfg[_FLOOR_Z], cfg[_F_ZONE])
    k = min(kj, ks, kr, kf)
    code = FREE
    if k < 1.0:
        if kj == k:
            code = JOINT + joint
        if ks == k:
            code = SINGULAR
        if kr == k:
            code = REACH
        if kf == k:
            code = FLOOR
    return k, code


@njit(cache=True)
def _direction_gains(
    q, dq_fwd, tangent, p_tcp, p_shoulder, p_wrist, cfg, sv_now, sv_fwd
):  # pragma: no cover - compiled
    """(gain_fwd, gain_bwd, code_fwd, code_bwd, sv_now) for motion along +t and −t.

    q (6,) [rad]; dq_fwd (6,) joint rates per unit speed along +t [rad/m]; tangent (3,) and
    the positions (3,) [m] in the base frame; cfg (21,) packed limits; sv_now, sv_fwd: σ_min
    of J at q and a small step ahead along +t (to first order −t sees the opposite trend).
    """
    sv_bwd = 2.0 * sv_now - sv_fwd
    g_fwd, c_fwd = _direction_gain(
        q, dq_fwd, tangent, p_tcp, p_shoulder, p_wrist, cfg, 1.0, sv_now, sv_fwd
    )
    g_bwd, c_bwd = _direction_gain(
        q, dq_fwd, tangent, p_tcp, p_shoulder, p_wrist, cfg, -1.0, sv_now, sv_bwd
    )
    return g_fwd, g_bwd, c_fwd, c_bwd, sv_now


@njit(cache=True)
def _gains_kernel(
    q, J, tangent, p_tcp, p_shoulder, p_wrist, cfg, dq_fwd, q_ahead
):  # pragma: no cover - compiled
    """The gains, without a look-ahead Jacobian when σ_min(J) is above the slowing zone.

    Writes dq_fwd (6,) = J⁺ [t; 0], the joint rates per unit speed along +t [rad/m]. If
    σ_min(J) is inside the zone, writes q_ahead (6,) = q + 0.01 rad along dq_fwd and returns
    (nan, nan, LOOK_AHEAD, LOOK_AHEAD, σ_min(J)): the caller evaluates σ_min of the Jacobian
    at q_ahead and finishes with :func:`_direction_gains`. Otherwise returns what
    :func:`_direction_gains` returns.
    """
    sv_now = sigma_min(J)
    twist = np.zeros(6)  # [t; 0]
    for i in range(3):
        twist[i] = tangent[i]
    dls_rates(J, twist, 1e-9, 6, dq_fwd)
    if _ramp(sv_now, cfg[_S_STOP], cfg[_S_ZONE]) < 1.0:
        nn = 0.0
        for i in range(6):
            nn += dq_fwd[i] * dq_fwd[i]
        step = LOOK_AHEAD_STEP / max(math.sqrt(nn), 1e-9)
        for i in range(6):
            q_ahead[i] = q[i] + step * dq_fwd[i]
        return math.nan, math.nan, LOOK_AHEAD, LOOK_AHEAD, sv_now
    # above the zone the singularity factor is 1 whatever σ_min does ahead
    return _direction_gains(q, dq_fwd, tangent, p_tcp, p_shoulder, p_wrist, cfg, sv_now, sv_now)


def _describe(code: int) -> str:
    if code >= JOINT:
        return f"joint {code - JOINT + 1} limit"
    return {FLOOR: "floor", REACH: "reach limit", SINGULAR: "singularity"}[code]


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
        self._cfg = np.zeros(21)  # (21,) what the kernels read, see _pack_params
        self.q_lower = q_lower
        self.q_upper = q_upper
        self.reach_max = reach_max
        self.params = params or ConstraintParams()
        self._codes = (FREE, FREE)  # limiting constraint of +t, −t at the last call
        self._dq_fwd = np.zeros(6)  # (6,) joint rates per unit speed along +t [rad/m]
        self._q_ahead = np.zeros(6)  # (6,) look-ahead joint angles [rad]

    # q_lower, q_upper, reach_max and params live in _cfg; the joint limits read as views
    @property
    def q_lower(self) -> np.ndarray:
        """(6,) lower joint limits [rad] (a view: writing into it changes the limits)."""
        return self._cfg[_Q_LO]

    @q_lower.setter
    def q_lower(self, value: np.ndarray) -> None:
        self._cfg[_Q_LO] = value

    @property
    def q_upper(self) -> np.ndarray:
        """(6,) upper joint limits [rad] (a view: writing into it changes the limits)."""
        return self._cfg[_Q_HI]

    @q_upper.setter
    def q_upper(self, value: np.ndarray) -> None:
        self._cfg[_Q_HI] = value

    @property
    def reach_max(self) -> float:
        """Distance shoulder → wrist centre at full extension [m]."""
        return float(self._cfg[_REACH_MAX])

    @reach_max.setter
    def reach_max(self, value: float) -> None:
        self._cfg[_REACH_MAX] = float(value)

    @property
    def params(self) -> ConstraintParams:
        return self._params

    @params.setter
    def params(self, params: ConstraintParams) -> None:
        self._params = params
        _pack_params(params, self._cfg)

    def set_params(self, params: ConstraintParams) -> None:
        self.params = params

    @property
    def reason(self) -> str:
        """What limited the last :meth:`gains`, e.g. "floor, joint 3 limit"; "" if nothing."""
        return ", ".join(sorted({_describe(c) for c in self._codes if c != FREE}))

    def joint_factor(self, q: np.ndarray, dq_dir: np.ndarray) -> tuple[float, int]:
        """Factor for moving with joint direction dq_dir (6,); and the limiting joint (or -1)."""
        c = self._cfg
        k, which = _joint_factor(q, dq_dir, 1.0, c[_Q_LO], c[_Q_HI], c[_J_STOP], c[_J_ZONE])
        return float(k), int(which)

    def singular_factor(self, sv_now: float, sv_next: float) -> float:
        """Factor given σ_min(J) now and after a small step in the motion direction."""
        c = self._cfg
        return float(_singular_factor(float(sv_now), float(sv_next), c[_S_STOP], c[_S_ZONE]))

    def reach_factor(self, p_shoulder: np.ndarray, p_wrist: np.ndarray, d: np.ndarray) -> float:
        """Factor for TCP motion along d (3,); shoulder and wrist positions (3,) [m], base frame."""
        c = self._cfg
        return float(
            _reach_factor(p_shoulder, p_wrist, d, 1.0, c[_REACH_MAX], c[_R_STOP], c[_R_ZONE])
        )

    def floor_factor(self, z_tcp: float, dz: float) -> float:
        """Factor for the TCP at height z_tcp [m] moving with vertical rate dz (base frame)."""
        c = self._cfg
        return float(_floor_factor(float(z_tcp), float(dz), c[_FLOOR_Z], c[_F_ZONE]))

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
        """(gain_fwd, gain_bwd) for motion along +t / −t; ``reason`` names what is < 1.

        Args:
            q: (6,) joint angles [rad]; J: (6, 6) TCP Jacobian at q.
            tangent: (3,) unit path tangent in the base frame.
            p_tcp, p_shoulder, p_wrist: (3,) positions in the base frame [m].
            jacobian: q → (6, 6) Jacobian, evaluated a small step ahead for the singularity
                trend; called only when σ_min(J) is inside the slowing zone (sing_zone), with
                a (6,) buffer that the next call overwrites.
        """
        cfg, dq_fwd = self._cfg, self._dq_fwd
        g_fwd, g_bwd, c_fwd, c_bwd, sv_now = _gains_kernel(
            q, J, tangent, p_tcp, p_shoulder, p_wrist, cfg, dq_fwd, self._q_ahead
        )
        if c_fwd == LOOK_AHEAD:
            sv_fwd = sigma_min(jacobian(self._q_ahead))
            g_fwd, g_bwd, c_fwd, c_bwd, _ = _direction_gains(
                q, dq_fwd, tangent, p_tcp, p_shoulder, p_wrist, cfg, sv_now, sv_fwd
            )
        self._codes = (c_fwd, c_bwd)
        return g_fwd, g_bwd
