"""Polyline with circular blends at the interior corners (C¹ geometry).

Each interior corner P_i with turning angle θ_i is replaced by a circular arc
tangent to both adjacent segments. The tangent (set-back) length of the arc is
l_i = r tan(θ_i/2) with r = ``blend_radius``; **if the segments are too short
the radius is shrunk**: l_i is limited to half of each adjacent segment (the
whole segment for the first and last segment, which only carry one blend), and
the corner radius becomes r_i = l_i / tan(θ_i/2) <= blend_radius (see
:attr:`Polyline.corner_radii`). Collinear corners (θ < 1e-9 rad) get no arc;
a full reversal (θ ≈ π) cannot be blended and raises PathError.

Arc length is exact piecewise (lines + arcs). The frame is a rotation-minimising
frame (see :mod:`paths.frames`), initial normal = Frenet normal at s = 0 if the
path starts on an arc, otherwise the world -z reference normal.
"""

from __future__ import annotations

import math
from bisect import bisect_right
from typing import Any

import numpy as np

from ._validate import FloatArray, as_float, as_points, readonly
from .base import Path, clamp_s, clamp_s_array, scalar_frame
from .errors import PathError
from .frames import RMFTable, initial_normal

_ARC_NODE_STEP = math.pi / 60.0  # RMF table spacing on arcs [rad]
_COARSE_ARC_STEP = math.pi / 16.0  # closest-point coarse sampling on arcs [rad]


class Polyline(Path):
    """Blended polyline through ``points`` (N, 3) [m], N in [2, 10000], with
    corner blend radius ``blend_radius`` > 0 [m] (an upper bound, see module
    docstring)."""

    kind = "polyline"

    def __init__(self, points: Any, blend_radius: float, *, name: str | None = None):
        self.points = as_points(points, "points")  # (N, 3) [m]
        self.blend_radius = as_float(blend_radius, "blend_radius", gt=0.0)  # [m]
        self.name = self.kind if name is None else str(name)
        pieces, radii = _build_pieces(self.points, self.blend_radius)
        self.corner_radii = readonly(np.array(radii))  # (N-2,) [m], 0 = no arc
        # per piece j: origin (line start / arc centre), U (line dir / arc u1),
        # W (arc w1 / 0), radius (0 for lines), length [m]
        self._origin = readonly(np.array([p[0] for p in pieces]))  # (J, 3)
        self._U = readonly(np.array([p[1] for p in pieces]))  # (J, 3)
        self._W = readonly(np.array([p[2] for p in pieces]))  # (J, 3)
        self._rad = readonly(np.array([p[3] for p in pieces]))  # (J,)
        lengths = np.array([p[4] for p in pieces])  # (J,)
        self._L = float(lengths.sum())
        self._start = readonly(np.concatenate(([0.0], np.cumsum(lengths)[:-1])))
        self._start_list: list[float] = self._start.tolist()
        self._pieces = [
            (tuple(o), tuple(u), tuple(w), float(r))
            for o, u, w, r in zip(
                self._origin.tolist(), self._U.tolist(), self._W.tolist(), self._rad, strict=True
            )
        ]
        s_nodes = self._node_table(lengths, _ARC_NODE_STEP, 4)
        self._coarse = self._node_table(lengths, _COARSE_ARC_STEP, 2)
        x, r1, r2 = self._derivatives(s_nodes)
        t = r1 / np.linalg.norm(r1, axis=1)[:, None]
        self._rmf = RMFTable(s_nodes, x, t, initial_normal(t[0], r2[0], self._L))
        self._freeze()

    @property
    def length(self) -> float:
        return self._L

    # -------------------------------------------------------------- scalar
    def _eval(
        self, s: float
    ) -> tuple[tuple[float, float, float], tuple[float, float, float], float]:
        """(position, unit tangent, curvature) at clamped s."""
        sig = s * self._L
        j = bisect_right(self._start_list, sig) - 1
        if j < 0:
            j = 0
        o, u, w, r = self._pieces[j]
        loc = sig - self._start_list[j]
        if r == 0.0:
            return (o[0] + loc * u[0], o[1] + loc * u[1], o[2] + loc * u[2]), u, 0.0
        phi = loc / r
        c, si = math.cos(phi), math.sin(phi)
        p = (
            o[0] + r * (c * u[0] + si * w[0]),
            o[1] + r * (c * u[1] + si * w[1]),
            o[2] + r * (c * u[2] + si * w[2]),
        )
        t = (c * w[0] - si * u[0], c * w[1] - si * u[1], c * w[2] - si * u[2])
        return p, t, 1.0 / r

    def position(self, s: float) -> FloatArray:
        return np.array(self._eval(clamp_s(s))[0])

    def tangent(self, s: float) -> FloatArray:
        return np.array(self._eval(clamp_s(s))[1])

    def curvature(self, s: float) -> float:
        return self._eval(clamp_s(s))[2]

    def frame_at(self, s: float) -> tuple[FloatArray, FloatArray]:
        s = clamp_s(s)
        p, t, _ = self._eval(s)
        n = self._rmf.normal(s, t[0], t[1], t[2])
        return scalar_frame(p[0], p[1], p[2], t, n)

    # ---------------------------------------------------------- vectorised
    def _derivatives(self, s: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        sig = s * self._L
        j = np.clip(np.searchsorted(self._start, sig, side="right") - 1, 0, None)
        loc = (sig - self._start[j])[:, None]  # (N, 1) [m]
        rad = self._rad[j][:, None]
        arc = rad > 0.0
        rs = np.where(arc, rad, 1.0)
        phi = np.where(arc, loc / rs, 0.0)
        c, si = np.cos(phi), np.sin(phi)
        o, u, w = self._origin[j], self._U[j], self._W[j]
        radial = c * u + si * w
        r = np.where(arc, o + rad * radial, o + loc * u)
        t = np.where(arc, c * w - si * u, u)
        r2 = np.where(arc, -(self._L**2 / rs) * radial, 0.0)
        return r, self._L * t, r2

    def positions(self, s: Any) -> FloatArray:
        return self._derivatives(clamp_s_array(s))[0]

    def frames(self, s: Any) -> FloatArray:
        s = clamp_s_array(s)
        _, r1, _ = self._derivatives(s)
        t = r1 / self._L
        n = self._rmf.normals(s, t)
        return np.stack((t, n, np.cross(t, n)), axis=-1)

    def _coarse_s(self) -> FloatArray:
        return self._coarse

    def _node_table(self, lengths: FloatArray, arc_step: float, min_arc: int) -> FloatArray:
        """(M,) increasing s nodes: piece ends plus arc subdivisions of
        <= ``arc_step`` rad (at least ``min_arc`` per arc)."""
        nodes = [0.0]
        for j, ln in enumerate(lengths.tolist()):
            r = float(self._rad[j])
            m = 1 if r == 0.0 else max(min_arc, math.ceil(ln / r / arc_step))
            nodes.extend((self._start_list[j] + ln * (np.arange(1, m + 1) / m)).tolist())
        s_nodes = np.array(nodes) / self._L
        s_nodes[-1] = 1.0
        return readonly(s_nodes[np.concatenate(([True], np.diff(s_nodes) > 1e-15))])

    def _params(self) -> dict[str, Any]:
        return {"points": self.points.tolist(), "blend_radius": self.blend_radius}


def _build_pieces(
    pts: FloatArray, radius: float
) -> tuple[list[tuple[Any, Any, Any, float, float]], list[float]]:
    """Pieces (origin, U, W, radius, length) and the corner radii (N-2)."""
    seg = np.diff(pts, axis=0)  # (m, 3)
    seg_len = np.linalg.norm(seg, axis=1)  # (m,)
    d = seg / seg_len[:, None]  # (m, 3) unit directions
    m = len(seg)
    setback = np.zeros(m + 1)  # l_i at point i [m]
    radii = [0.0] * max(m - 1, 0)
    theta = np.zeros(m + 1)
    for i in range(1, m):
        cos_t = float(np.clip(d[i - 1] @ d[i], -1.0, 1.0))
        th = math.acos(cos_t)
        if th < 1e-9:
            continue
        if th > math.pi - 1e-6:
            raise PathError(f"points[{i}]", "path reverses direction (cannot blend)")
        th_half = math.tan(0.5 * th)
        avail_prev = seg_len[i - 1] * (1.0 if i == 1 else 0.5)
        avail_next = seg_len[i] * (1.0 if i == m - 1 else 0.5)
        lset = min(radius * th_half, avail_prev, avail_next)
        setback[i], theta[i], radii[i - 1] = lset, th, lset / th_half
    zero = (0.0, 0.0, 0.0)
    pieces: list[tuple[Any, Any, Any, float, float]] = []
    for i in range(m):
        ln = seg_len[i] - setback[i] - setback[i + 1]
        if ln > 1e-12:
            pieces.append((pts[i] + setback[i] * d[i], d[i], zero, 0.0, float(ln)))
        j = i + 1
        if j < m and setback[j] > 0.0:
            r, th = radii[j - 1], theta[j]
            if r * th <= 1e-12:
                continue
            perp = d[j] - math.cos(th) * d[i]
            perp /= np.linalg.norm(perp)
            t1 = pts[j] - setback[j] * d[i]
            centre = t1 + r * perp
            pieces.append((centre, -perp, d[i], float(r), float(r * th)))
    if not pieces:  # pragma: no cover - excluded by point validation
        raise PathError("points", "degenerate polyline (zero length)")
    return pieces, radii
