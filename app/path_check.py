"""Per-sample reachability of a path, for the path designer's preview.

:func:`app.reachability.check_reachable` answers "can the arm follow the whole path?" and stops
at the first failure. The designer needs to colour the whole curve, so
:func:`check_path_segments` keeps going: IK (``controllers.ik.solve_ik``, tool pointing down,
as in the simulation) at every sample, warm-started from the previous solution; after an
unreachable sample the next one is tried from the previous solution and then from the home
pose. Each sample gets

- ``reachable``: IK found a solution inside the joint limits (and without a jump of more than
  0.5 rad from the previous sample, which the arm cannot do along the path);
- ``margin_deg``: the smallest distance of any joint to its limit [deg] (NaN if unreachable),
  ``margin_joint`` the joint (1-based) it belongs to;
- ``sigma_min``: the smallest singular value of the 6x6 TCP Jacobian (NaN if unreachable);
- ``status``: ``"unreachable"``, ``"near limit"`` (margin < 15 deg), ``"near singularity"``
  (sigma_min < 0.05) or ``"ok"`` (the first that applies).

Consecutive samples with the same non-"ok" status form a :class:`Segment` ``(s0, s1, reason,
status, fails)``. ``fails`` is True when the segment is unreachable or crosses the hard limits
of :func:`controllers.ik.check_path_reachable` (margin < 3 deg, sigma_min < 0.02), i.e. where
``guidesim run`` would refuse the path. ``PathCheck.ok`` is False iff any segment fails, and
``PathCheck.message`` is one line, e.g. ``"s=0.62–0.80: joint 3 within 2.1 deg of its limit"``.
``PathCheck.to_dict()`` is the JSON form for the web UI (per-sample arrays as lists).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Any, NamedTuple

import numpy as np
import pinocchio as pin

from app.reachability import _robot
from controllers.dual_loop import DualLoopController
from controllers.ik import IKError, solve_ik
from controllers.kernels import sigma_min
from paths import Path

NEAR_LIMIT_DEG = 15.0
NEAR_SINGULAR = 0.05
HARD_LIMIT_DEG = 3.0  # as check_path_reachable's min_margin_deg
HARD_SINGULAR = 0.02  # as check_path_reachable's min_singular
MAX_JUMP_RAD = 0.5  # as check_path_reachable

OK = "ok"
NEAR_LIMIT = "near limit"
NEAR_SINGULARITY = "near singularity"
UNREACHABLE = "unreachable"


class Segment(NamedTuple):
    """A run of consecutive samples with the same non-"ok" status."""

    s0: float
    s1: float
    reason: str  # e.g. "joint 3 within 2.1 deg of its limit"
    status: str
    fails: bool  # unreachable or past the hard limits

    def describe(self) -> str:
        span = f"s={self.s0:.2f}" if self.s0 == self.s1 else f"s={self.s0:.2f}–{self.s1:.2f}"
        return f"{span}: {self.reason}"


@dataclass(frozen=True)
class PathCheck:
    """Result of :func:`check_path_segments`; arrays are (n,)."""

    ok: bool
    message: str
    s: np.ndarray
    positions: np.ndarray  # (n, 3) [m]
    reachable: np.ndarray  # bool
    margin_deg: np.ndarray  # nan where unreachable
    margin_joint: np.ndarray  # int, 1-based (0 where unreachable)
    sigma_min: np.ndarray  # nan where unreachable
    status: tuple[str, ...]
    segments: tuple[Segment, ...]
    q: np.ndarray  # (n, 6) joint solutions [rad] (nan where unreachable)

    @property
    def min_margin_deg(self) -> float:
        m = self.margin_deg[np.isfinite(self.margin_deg)]
        return float(m.min()) if len(m) else float("nan")

    @property
    def min_sigma(self) -> float:
        m = self.sigma_min[np.isfinite(self.sigma_min)]
        return float(m.min()) if len(m) else float("nan")

    def to_dict(self) -> dict[str, Any]:
        def nan_none(a: np.ndarray) -> list[float | None]:
            return [float(x) if np.isfinite(x) else None for x in a]

        return {
            "ok": self.ok,
            "message": self.message,
            "s": self.s.tolist(),
            "positions": self.positions.tolist(),
            "reachable": self.reachable.tolist(),
            "margin_deg": nan_none(self.margin_deg),
            "margin_joint": self.margin_joint.tolist(),
            "sigma_min": nan_none(self.sigma_min),
            "status": list(self.status),
            "segments": [seg._asdict() for seg in self.segments],
            "min_margin_deg": _none_if_nan(self.min_margin_deg),
            "min_sigma": _none_if_nan(self.min_sigma),
        }


def _none_if_nan(x: float) -> float | None:
    return x if np.isfinite(x) else None


@lru_cache(maxsize=1)
def _arm_geometry() -> tuple[np.ndarray, float, float, float]:
    """(TCP → wrist-centre offset (3,) with the tool down, shoulder radius and height [m],
    shoulder → wrist-centre distance at full extension [m])."""
    model, home, _ = _robot()
    data = model.model.createData()
    pin.framesForwardKinematics(model.model, data, home)
    tcp = data.oMf[model.tcp_id].translation
    shoulder, wrist = data.oMi[2].translation, data.oMi[5].translation
    reach = DualLoopController._reach_max(model)
    return wrist - tcp, float(np.hypot(shoulder[0], shoulder[1])), float(shoulder[2]), reach


def shoulder_distance(p: np.ndarray) -> tuple[float, float]:
    """(distance from the shoulder to the wrist centre for a TCP at p with the tool down,
    the arm's largest such distance) [m]; the first exceeding the second = out of reach."""
    offset, r_s, z_s, reach = _arm_geometry()
    w = np.asarray(p, dtype=float) + offset
    return float(np.hypot(np.hypot(w[0], w[1]) - r_s, w[2] - z_s)), reach


def _classify(margin: float, sv: float) -> str:
    if margin < NEAR_LIMIT_DEG:
        return NEAR_LIMIT
    if sv < NEAR_SINGULAR:
        return NEAR_SINGULARITY
    return OK


def check_path_segments(path: Path, n: int = 200) -> PathCheck:
    """Check ``n`` evenly spaced samples of ``path`` (see the module docstring)."""
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 2:
        raise ValueError(f"n must be an integer >= 2 (got {n!r})")
    model, home, R_hold = _robot()
    s = np.linspace(0.0, 1.0, int(n))
    pos = path.positions(s)
    reachable = np.zeros(n, dtype=bool)
    margins = np.full(n, np.nan)
    joints = np.zeros(n, dtype=int)
    svs = np.full(n, np.nan)
    qs = np.full((n, 6), np.nan)
    why: list[str] = [""] * n  # reason of unreachable samples
    q_prev: np.ndarray | None = None  # last solution, None after a failure
    q_warm = home.copy()
    for i, p in enumerate(pos):
        dist, reach = shoulder_distance(p)
        if dist > reach:  # no need to ask IK
            why[i] = f"out of reach ({dist - reach:.3f} m beyond full extension)"
            q_prev = None
            continue
        starts = [q_warm] if q_prev is not None else [q_warm, home]
        q = None
        err = ""
        for q0 in starts:
            try:
                q = solve_ik(model, p, R_hold, q0, tol=1e-8)
                break
            except IKError as exc:
                err = str(exc)
        if q is None:
            why[i] = _ik_reason(err, p)
            q_prev = None
            continue
        if q_prev is not None and float(np.max(np.abs(q - q_prev))) > MAX_JUMP_RAD:
            why[i] = "the joint solution jumps (branch switch)"
            q_prev, q_warm = None, q
            continue
        reachable[i] = True
        qs[i] = q
        margin = np.minimum(q - model.q_lower, model.q_upper - q)
        j = int(np.argmin(margin))
        margins[i] = float(np.degrees(margin[j]))
        joints[i] = j + 1
        svs[i] = float(sigma_min(model.tcp_jacobian(q)))
        q_prev = q_warm = q
    status = tuple(
        UNREACHABLE if not reachable[i] else _classify(margins[i], svs[i]) for i in range(n)
    )
    segments = _segments(s, status, reachable, margins, joints, svs, why)
    ok = not any(seg.fails for seg in segments)
    return PathCheck(
        ok=ok,
        message=_message(path, ok, segments, margins, svs),
        s=s,
        positions=pos,
        reachable=reachable,
        margin_deg=margins,
        margin_joint=joints,
        sigma_min=svs,
        status=status,
        segments=tuple(segments),
        q=qs,
    )


def _ik_reason(err: str, p: np.ndarray) -> str:
    dist, reach = shoulder_distance(p)
    if dist > reach - 0.005:
        return "out of reach (at full extension)"
    if "beyond its limit" in err:
        joint = err.split("joint ", 1)[1].split(" ", 1)[0] if "joint " in err else "?"
        return f"joint {joint} would pass its limit"
    return "no IK solution with the tool down"


def _segments(
    s: np.ndarray,
    status: tuple[str, ...],
    reachable: np.ndarray,
    margins: np.ndarray,
    joints: np.ndarray,
    svs: np.ndarray,
    why: list[str],
) -> list[Segment]:
    out: list[Segment] = []
    i, n = 0, len(s)
    while i < n:
        if status[i] == OK:
            i += 1
            continue
        j = i
        while j + 1 < n and status[j + 1] == status[i]:
            j += 1
        idx = np.arange(i, j + 1)
        kind = status[i]
        if kind == UNREACHABLE:
            reasons = [why[k] for k in idx]
            reason = max(set(reasons), key=reasons.count)
            fails = True
        elif kind == NEAR_LIMIT:
            k = int(idx[np.argmin(margins[idx])])
            reason = f"joint {joints[k]} within {margins[k]:.1f} deg of its limit"
            fails = bool(margins[k] < HARD_LIMIT_DEG or np.nanmin(svs[idx]) < HARD_SINGULAR)
        else:
            k = int(idx[np.argmin(svs[idx])])
            reason = f"near a singularity (sigma_min {svs[k]:.3f})"
            fails = bool(svs[k] < HARD_SINGULAR)
        out.append(Segment(float(s[i]), float(s[j]), reason, kind, fails))
        i = j + 1
    return out


def _message(
    path: Path, ok: bool, segments: list[Segment], margins: np.ndarray, svs: np.ndarray
) -> str:
    if ok:
        finite = np.isfinite(margins)
        head = (
            f"reachable with the tool down (min joint-limit margin "
            f"{np.nanmin(margins[finite]):.1f} deg, min sigma_min {np.nanmin(svs[finite]):.3f})"
        )
        if segments:
            head += "; warnings: " + "; ".join(seg.describe() for seg in segments)
        return head
    return "; ".join(seg.describe() for seg in segments if seg.fails)
