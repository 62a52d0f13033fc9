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

The scalar evaluation (``frame_at``/``frame_into``, ``position``, ``tangent``,
``curvature``) is one compiled kernel family (:func:`_polyline_eval`,
:func:`_polyline_frame`) reading two read-only tables packed once in the
constructor (:attr:`Polyline._kf`, :attr:`Polyline._ki`, see
:func:`_polyline_tables`); the vectorised methods use numpy.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit

from ._validate import FloatArray, as_float, as_points, readonly
from .base import Path, clamp_s, clamp_s_array
from .errors import PathError
from .frames import RMFTable, initial_normal, interval_index, rmf_normal, store_frame

_ARC_NODE_STEP = math.pi / 60.0  # RMF table spacing on arcs [rad]
_COARSE_ARC_STEP = math.pi / 16.0  # closest-point coarse sampling on arcs [rad]


@njit(cache=True, inline="always")
def _polyline_tables(kf, ki):  # pragma: no cover - compiled
    """Views of the packed tables of a polyline with J pieces and M RMF nodes.

    ki (2,) int64: J, M. kf (1 + (J + 1) + 10J + 4M,) float64: L [m]; piece start
    arc lengths with L appended (J + 1,) [m]; per piece (10J, i.e. (J, 10)
    row-major) origin (line start / arc centre) [m] (3), U (line direction / arc
    u1) (3), W (arc w1 / 0) (3), radius [m] (0 for lines); RMF node s (M,); RMF
    normals (3M, i.e. (M, 3) row-major).
    Returns (L, bounds (J + 1,), piece (10J,), rmf s (M,), rmf normals (3M,)).
    """
    n, m = ki[0], ki[1]
    o = 2 + 11 * n
    return kf[0], kf[1 : 2 + n], kf[2 + n : o], kf[o : o + m], kf[o + m : o + 4 * m]


@njit(cache=True, inline="always")
def _polyline_eval(kf, ki, s):  # pragma: no cover - compiled
    """(position (3-tuple) [m], unit tangent (3-tuple), curvature [1/m] (0 on
    lines)) at clamped s (the tables: :func:`_polyline_tables`)."""
    L, bounds, piece, _, _ = _polyline_tables(kf, ki)
    sig = s * L
    j = interval_index(bounds, sig)
    p = piece[10 * j : 10 * j + 10]
    o0, o1, o2 = p[0], p[1], p[2]
    u0, u1, u2 = p[3], p[4], p[5]
    w0, w1, w2 = p[6], p[7], p[8]
    r = p[9]
    loc = sig - bounds[j]
    if r == 0.0:
        return (o0 + loc * u0, o1 + loc * u1, o2 + loc * u2), (u0, u1, u2), 0.0
    phi = loc / r
    c, si = math.cos(phi), math.sin(phi)
    pos = (
        o0 + r * (c * u0 + si * w0),
        o1 + r * (c * u1 + si * w1),
        o2 + r * (c * u2 + si * w2),
    )
    return pos, (c * w0 - si * u0, c * w1 - si * u1, c * w2 - si * u2), 1.0 / r


@njit(cache=True)
def _polyline_frame(kf, ki, s, r, R):  # pragma: no cover - compiled
    """r (3,) = r_p(s) [m] and R (3, 3) = [t n b] (RMF normal), in place, for clamped s."""
    (px, py, pz), (tx, ty, tz), _ = _polyline_eval(kf, ki, s)
    _, _, _, s_nodes, normal = _polyline_tables(kf, ki)
    nx, ny, nz = rmf_normal(s_nodes, normal, s, tx, ty, tz)
    r[0], r[1], r[2] = px, py, pz
    store_frame(tx, ty, tz, nx, ny, nz, R)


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
        s_nodes = self._node_table(lengths, _ARC_NODE_STEP, 4)
        self._coarse = self._node_table(lengths, _COARSE_ARC_STEP, 2)
        x, r1, r2 = self._derivatives(s_nodes)
        t = r1 / np.linalg.norm(r1, axis=1)[:, None]
        self._rmf = RMFTable(s_nodes, x, t, initial_normal(t[0], r2[0], self._L))
        # the compiled kernels' tables, layout in _polyline_tables
        piece = np.column_stack((self._origin, self._U, self._W, self._rad))
        rmf_n = self._rmf.node_normals
        parts = ([self._L], self._start, [self._L], piece.ravel(), s_nodes, rmf_n.ravel())
        self._kf = readonly(np.concatenate(parts))
        self._ki = readonly(np.array((len(pieces), s_nodes.size), dtype=np.int64))
        self._freeze()

    @property
    def length(self) -> float:
        return self._L

    # -------------------------------------------------------------- scalar
    def _eval(
        self, s: float
    ) -> tuple[tuple[float, float, float], tuple[float, float, float], float]:
        """(position, unit tangent, curvature) at clamped s (:func:`_polyline_eval`)."""
        return _polyline_eval(self._kf, self._ki, s)

    def position(self, s: float) -> FloatArray:
        return np.array(self._eval(clamp_s(s))[0])

    def tangent(self, s: float) -> FloatArray:
        return np.array(self._eval(clamp_s(s))[1])

    def curvature(self, s: float) -> float:
        return self._eval(clamp_s(s))[2]

    def frame_at(self, s: float) -> tuple[FloatArray, FloatArray]:
        r, R = np.empty(3), np.empty((3, 3))
        _polyline_frame(self._kf, self._ki, clamp_s(s), r, R)
        return r, R

    def frame_into(self, s: float, r_out: FloatArray, R_out: FloatArray) -> None:
        _polyline_frame(self._kf, self._ki, clamp_s(s), r_out, R_out)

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
        start = self._start.tolist()
        for j, ln in enumerate(lengths.tolist()):
            r = float(self._rad[j])
            m = 1 if r == 0.0 else max(min_arc, math.ceil(ln / r / arc_step))
            nodes.extend((start[j] + ln * (np.arange(1, m + 1) / m)).tolist())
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
