"""Inverse kinematics for a TCP pose, and the path reachability check built on it.

Damped least squares on the nominal model's kinematics (exact: the model mismatch is in the
inertias only). Used to place the robot at a path's start and to check, before a path is used,
that the whole path can be followed with the tool orientation held.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from controllers.kernels import sigma_min
from controllers.nominal_model import LWA, NominalModel


class IKError(RuntimeError):
    """No joint solution was found; message says where and why."""


def solve_ik(
    model: NominalModel,
    p_target: np.ndarray,
    R_target: np.ndarray,
    q_init: np.ndarray,
    *,
    tol: float = 1e-10,
    max_iter: int = 200,
) -> np.ndarray:
    """Joint angles (6,) putting the TCP at p_target (3,) [m] with orientation R_target (3, 3).

    Raises :class:`IKError` if the residual stays above ``tol`` (position [m] / rotation [rad])
    or a joint leaves its limits.
    """
    pm, data = model.model, pin.Data(model.model)
    q = np.array(q_init, dtype=float)
    err = np.inf
    for _ in range(max_iter):
        pin.framesForwardKinematics(pm, data, q)
        oMf = data.oMf[model.tcp_id]
        e = np.concatenate([p_target - oMf.translation, pin.log3(R_target @ oMf.rotation.T)])
        err = float(np.linalg.norm(e))
        if err < tol:
            break
        J = pin.computeFrameJacobian(pm, data, q, model.tcp_id, LWA)
        lam2 = 1e-6 + 1e-2 * min(err, 1.0) ** 2
        dq = J.T @ np.linalg.solve(J @ J.T + lam2 * np.eye(6), e)
        step = float(np.max(np.abs(dq)))
        if step > 0.2:
            dq *= 0.2 / step
        q = q + dq
    else:
        raise IKError(f"IK did not converge (residual {err:.2e}) for TCP at {p_target.round(4)}")
    if np.any(q < model.q_lower - 1e-9) or np.any(q > model.q_upper + 1e-9):
        worst = int(np.argmax(np.maximum(model.q_lower - q, q - model.q_upper)))
        raise IKError(f"joint {worst + 1} beyond its limit at TCP {p_target.round(4)}")
    return q


@dataclass(frozen=True)
class Reachability:
    """Result of :func:`check_path_reachable`."""

    reachable: bool
    reason: str  # "" when reachable, else where and why
    min_joint_margin_deg: float  # smallest distance to a joint limit along the path [deg]
    min_singular_value: float  # smallest σ_min(J) along the path [-]
    worst_s: float  # where the smallest margin (or the failure) is
    q_start: np.ndarray | None  # joint angles at s = 0, if reachable there
    s_samples: np.ndarray  # (N,) checked s
    joint_margin_deg: np.ndarray  # (N,) per sample (nan where unreachable)
    singular_value: np.ndarray  # (N,) per sample (nan where unreachable)


def check_path_reachable(
    model: NominalModel,
    positions: np.ndarray,
    R_hold: np.ndarray,
    q_init: np.ndarray,
    s_samples: np.ndarray,
    *,
    min_margin_deg: float = 3.0,
    min_singular: float = 0.02,
) -> Reachability:
    """Follow the sampled path positions (N, 3) by IK continuation from q_init.

    A sample fails if IK finds no solution, a joint comes within ``min_margin_deg`` of its
    limit, the smallest singular value of J drops below ``min_singular``, or consecutive
    solutions jump by more than 0.5 rad (a branch switch the arm cannot do along the path).
    """
    n = len(positions)
    margins = np.full(n, np.nan)
    svs = np.full(n, np.nan)
    q = np.array(q_init, dtype=float)
    q_start = None
    reason = ""
    fail_i = -1
    for i, p in enumerate(positions):
        try:
            q_new = solve_ik(model, p, R_hold, q, tol=1e-8)
        except IKError as exc:
            reason, fail_i = f"s={s_samples[i]:.3f}: {exc}", i
            break
        if i > 0 and float(np.max(np.abs(q_new - q))) > 0.5:
            reason, fail_i = f"s={s_samples[i]:.3f}: the joint solution jumps (branch switch)", i
            break
        q = q_new
        if i == 0:
            q_start = q.copy()
        margin = np.minimum(q - model.q_lower, model.q_upper - q)
        margins[i] = float(np.degrees(margin.min()))
        svs[i] = float(sigma_min(model.tcp_jacobian(q)))
        if margins[i] < min_margin_deg:
            j = int(np.argmin(margin))
            reason, fail_i = (
                f"s={s_samples[i]:.3f}: joint {j + 1} within {margins[i]:.1f} deg of its limit",
                i,
            )
            break
        if svs[i] < min_singular:
            reason, fail_i = (
                f"s={s_samples[i]:.3f}: near a singularity (sigma_min {svs[i]:.3f})",
                i,
            )
            break
    ok = fail_i < 0
    finite = np.isfinite(margins)
    worst = int(np.nanargmin(margins)) if finite.any() else 0
    return Reachability(
        reachable=ok,
        reason=reason,
        min_joint_margin_deg=float(np.nanmin(margins)) if finite.any() else float("nan"),
        min_singular_value=float(np.nanmin(svs)) if np.isfinite(svs).any() else float("nan"),
        worst_s=float(s_samples[fail_i if not ok else worst]),
        q_start=q_start,
        s_samples=np.asarray(s_samples),
        joint_margin_deg=margins,
        singular_value=svs,
    )
