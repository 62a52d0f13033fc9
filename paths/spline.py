"""Natural C² cubic spline through waypoints, re-parameterised by arc length.

Knots u_k are the cumulative chord lengths [m]; the second derivatives at the
waypoints solve the natural-end (r'' = 0 at both ends) tridiagonal system.

Arc-length parameterisation: every span is split into K u-uniform
sub-intervals ("nodes"); the arc length of each sub-interval is integrated by
8-point Gauss–Legendre quadrature. For a query s, u(s) is first estimated by
cubic Hermite interpolation of the node table (u_j, du/ds_j) and then refined
by safeguarded Newton steps (bisection fallback) on σ(u) - sL = 0, where
σ(u) = σ_j + ∫_{u_j}^u ‖r_u‖ du is evaluated with 8-point Gauss–Legendre over
the (short) remaining interval.
This gives u(s) to ~machine precision, so ‖dr/ds‖ = L to ~1e-12 relative.
The frame is a rotation-minimising frame on the node table (see
:mod:`paths.frames`); with natural end conditions the curvature at s = 0 is
zero, so the initial normal is the world -z reference normal.

The scalar evaluation (``frame_at``/``frame_into``, ``position``, ``tangent``,
``curvature``) is one compiled kernel family (:func:`_spline_locate`,
:func:`_spline_eval`, :func:`_spline_frame`) reading two read-only tables packed
once in the constructor (:attr:`Spline._kf`, :attr:`Spline._ki`, see
:func:`_spline_tables`); the vectorised methods use numpy.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import numpy.typing as npt
from numba import njit

from ._validate import FloatArray, as_points, readonly
from .base import Path, clamp_s, clamp_s_array
from .frames import RMFTable, initial_normal, interval_index, rmf_normal, store_frame

_GL8_X, _GL8_W = np.polynomial.legendre.leggauss(8)
_GL8_U, _GL8_WU = (_GL8_X + 1.0) / 2.0, _GL8_W / 2.0  # nodes / weights on [0, 1]
_NEWTON_TOL = 1e-6  # stop when the Newton step < tol * sub-interval (error ~ tol² * h)
_MAX_INV_ITERS = 60  # bisection fallback bound (never reached in practice)
_MAX_NODES = 1 << 17  # cap on the initial node-table size
_MAX_INTERVALS = 1 << 19  # cap on the adaptively refined table


@njit(cache=True, inline="always")
def _spline_tables(kf, ki):  # pragma: no cover - compiled
    """Views of the packed tables of a spline with M nodes and n spans.

    ki (M + 2,) int64: M, n, then the span index of every node (M,).
    kf (1 + 8M + 17n,) float64: L [m]; node s (M,); per node (4M, i.e. (M, 4)
    row-major) t0 = local parameter of the node [m], t1 = local parameter of the
    next node on the same span [m] (last node: t0), du/ds [m], σ = arc length from
    the start [m]; RMF normals (3M, i.e. (M, 3) row-major); per span (17n, i.e.
    (n, 17) row-major) the cubic coefficients c0, c1, c2, c3 (3 each, see
    :func:`natural_cubic_coefficients`) and q0..q4 of ‖r_u‖².
    Returns (L, s (M,), node (4M,), normal (3M,), span (17n,), span_of_node (M,)).
    """
    m, n = ki[0], ki[1]
    o = 1 + 8 * m
    return (
        kf[0],
        kf[1 : 1 + m],
        kf[1 + m : 1 + 5 * m],
        kf[1 + 5 * m : o],
        kf[o : o + 17 * n],
        ki[2 : 2 + m],
    )


def hermite(w, p0, m0, p1, m1):  # type: ignore[no-untyped-def]
    """Cubic Hermite interpolation at w ∈ [0, 1] between values p0, p1 with end slopes m0,
    m1 (per unit w); scalars or numpy arrays alike."""
    w2, w3 = w * w, w * w * w
    return (
        (2 * w3 - 3 * w2 + 1) * p0
        + (w3 - 2 * w2 + w) * m0
        + (-2 * w3 + 3 * w2) * p1
        + (w3 - w2) * m1
    )


_hermite = njit(cache=True, inline="always")(hermite)  # the same function, for the kernels


@njit(cache=True, inline="always")
def _spline_locate(kf, ki, s):  # pragma: no cover - compiled
    """(span k, local t [m]) of u(s) for clamped scalar s: Hermite estimate from the
    node table, then safeguarded Newton (bisection fallback) on σ(t) = sL, with σ
    by 8-point Gauss–Legendre on the remaining interval."""
    L, s_nodes, node, _, span, span_of_node = _spline_tables(kf, ki)
    j = interval_index(s_nodes, s)
    k = span_of_node[j]
    s0 = s_nodes[j]
    ds = s_nodes[j + 1] - s0
    w = (s - s0) / ds
    t0, t1 = node[4 * j], node[4 * j + 1]
    lo, hi = t0, t1
    m0, m1 = node[4 * j + 2] * ds, node[4 * (j + 1) + 2] * ds
    t = _hermite(w, t0, m0, t1, m1)
    if not (lo <= t and t <= hi):
        t = lo + w * (hi - lo)
    o = 17 * k + 12
    q0, q1, q2, q3, q4 = span[o], span[o + 1], span[o + 2], span[o + 3], span[o + 4]
    target = s * L - node[4 * j + 3]
    tol = _NEWTON_TOL * (t1 - t0)
    for _ in range(_MAX_INV_ITERS):
        span_t = t - t0
        acc = 0.0
        for i in range(8):
            u = t0 + _GL8_U[i] * span_t
            v = q0 + u * (q1 + u * (q2 + u * (q3 + u * q4)))
            acc += _GL8_WU[i] * math.sqrt(0.0 if v < 0.0 else v)  # = max(v, 0.0)
        err = acc * span_t - target
        if err > 0.0:
            hi = t
        else:
            lo = t
        v = q0 + t * (q1 + t * (q2 + t * (q3 + t * q4)))
        g = math.sqrt(0.0 if v < 0.0 else v)
        tn = t - err / g if g > 0.0 else 0.5 * (lo + hi)
        if not (lo <= tn and tn <= hi):
            tn = 0.5 * (lo + hi)
        if abs(tn - t) <= tol:
            return k, tn
        t = tn
    return k, t


@njit(cache=True, inline="always")
def _spline_eval(kf, ki, s):  # pragma: no cover - compiled
    """(r [m], r_u = dr/du [-], r_uu = d²r/du² [1/m]), 3-tuples, at clamped scalar s
    (the tables: :func:`_spline_tables`)."""
    k, t = _spline_locate(kf, ki, s)
    c = _spline_tables(kf, ki)[4][17 * k : 17 * k + 12]  # c0, c1, c2, c3 of span k
    a0, a1, a2 = c[0], c[1], c[2]
    b0, b1, b2 = c[3], c[4], c[5]
    c0, c1, c2 = c[6], c[7], c[8]
    d0, d1, d2 = c[9], c[10], c[11]
    r = (
        a0 + t * (b0 + t * (c0 + t * d0)),
        a1 + t * (b1 + t * (c1 + t * d1)),
        a2 + t * (b2 + t * (c2 + t * d2)),
    )
    ru = (
        b0 + t * (2.0 * c0 + 3.0 * t * d0),
        b1 + t * (2.0 * c1 + 3.0 * t * d1),
        b2 + t * (2.0 * c2 + 3.0 * t * d2),
    )
    ruu = (2.0 * c0 + 6.0 * t * d0, 2.0 * c1 + 6.0 * t * d1, 2.0 * c2 + 6.0 * t * d2)
    return r, ru, ruu


@njit(cache=True)
def _spline_frame(kf, ki, s, r, R):  # pragma: no cover - compiled
    """r (3,) = r_p(s) [m] and R (3, 3) = [t n b] (RMF normal), in place, for clamped s."""
    (px, py, pz), (x, y, z), _ = _spline_eval(kf, ki, s)
    g = math.sqrt(x * x + y * y + z * z)
    tx, ty, tz = x / g, y / g, z / g
    _, s_nodes, _, normal, _, _ = _spline_tables(kf, ki)
    nx, ny, nz = rmf_normal(s_nodes, normal, s, tx, ty, tz)
    r[0], r[1], r[2] = px, py, pz
    store_frame(tx, ty, tz, nx, ny, nz, R)


def natural_cubic_coefficients(pts: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Knots u (n+1,) [m] and span coefficients (n, 4, 3) so that on span k,
    r(u) = c0 + c1 t + c2 t² + c3 t³ with t = u - u_k."""
    h = np.linalg.norm(np.diff(pts, axis=0), axis=1)  # (n,)
    u = np.concatenate(([0.0], np.cumsum(h)))
    n = len(h)
    m2 = np.zeros_like(pts)  # second derivatives at the waypoints (n+1, 3)
    if n >= 2:
        slope = np.diff(pts, axis=0) / h[:, None]  # (n, 3)
        rhs = 6.0 * np.diff(slope, axis=0)  # (n-1, 3)
        diag = 2.0 * (h[:-1] + h[1:])  # (n-1,)
        off = h[1:-1]  # (n-2,) super/sub diagonal
        cp = np.zeros(n - 1)
        dp = np.zeros((n - 1, 3))
        cp[0] = off[0] / diag[0] if n > 2 else 0.0
        dp[0] = rhs[0] / diag[0]
        for i in range(1, n - 1):  # Thomas algorithm
            den = diag[i] - off[i - 1] * cp[i - 1]
            cp[i] = off[i] / den if i < n - 2 else 0.0
            dp[i] = (rhs[i] - off[i - 1] * dp[i - 1]) / den
        x = np.zeros((n - 1, 3))
        x[-1] = dp[-1]
        for i in range(n - 3, -1, -1):
            x[i] = dp[i] - cp[i] * x[i + 1]
        m2[1:-1] = x
    hk = h[:, None]
    coef = np.empty((n, 4, 3))
    coef[:, 0] = pts[:-1]
    coef[:, 1] = (pts[1:] - pts[:-1]) / hk - hk * (2.0 * m2[:-1] + m2[1:]) / 6.0
    coef[:, 2] = m2[:-1] / 2.0
    coef[:, 3] = (m2[1:] - m2[:-1]) / (6.0 * hk)
    return u, coef


class Spline(Path):
    """C² natural cubic spline through ``waypoints`` (N, 3) [m], N in [2, 10000],
    no two consecutive waypoints coincident; parameterised by normalised arc
    length s."""

    kind = "spline"

    def __init__(self, waypoints: Any, *, name: str | None = None) -> None:
        self.waypoints = as_points(waypoints, "waypoints")  # (N, 3) [m]
        self.name = self.kind if name is None else str(name)
        knots, coef = natural_cubic_coefficients(self.waypoints)
        n_spans = len(coef)
        self._knots = readonly(knots)
        self._coef = readonly(coef)  # (n, 4, 3)
        # ‖r_u‖² = q0 + q1 t + q2 t² + q3 t³ + q4 t⁴ per span (n, 5)
        b, c, d = coef[:, 1], coef[:, 2], coef[:, 3]
        dot = lambda x, y: np.einsum("ij,ij->i", x, y)  # noqa: E731
        q = np.stack(
            (
                dot(b, b),
                4 * dot(b, c),
                4 * dot(c, c) + 6 * dot(b, d),
                12 * dot(c, d),
                9 * dot(d, d),
            ),
            axis=1,
        )
        self._q = readonly(q)
        k_sub = max(4, min(16, _MAX_NODES // n_spans))
        h = np.diff(knots)
        # sub-interval table (span, t0, t1, length), adaptively refined
        span_i, t0_i, t1_i, sub_len, coarse_i = self._arc_table(h, k_sub)
        span = np.append(span_i, n_spans - 1)  # node table: J + 1 nodes
        t_loc = np.append(t0_i, h[-1])
        t_end = t1_i
        sigma = np.concatenate(([0.0], np.cumsum(sub_len)))
        self._L = float(sigma[-1])
        self._sigma = readonly(sigma)  # (n*K+1,) arc length at nodes [m]
        s_nodes = sigma / self._L
        s_nodes[-1] = 1.0
        self._s_nodes = readonly(s_nodes)  # (n*K+1,)
        self._span = span
        self._t_loc = readonly(t_loc)
        g = np.linalg.norm(self._ru(span, t_loc), axis=-1)
        self._dudS = readonly(self._L / g)  # du/ds at nodes [m]
        self._t_end = readonly(t_end)
        self._knot_s = readonly(np.append(s_nodes[:-1][t0_i == 0.0], 1.0))
        x, r1, r2 = self._derivatives(s_nodes)
        tan = r1 / np.linalg.norm(r1, axis=1)[:, None]
        self._rmf = RMFTable(s_nodes, x, tan, initial_normal(tan[0], r2[0], self._L))
        self._coarse = readonly(np.append(s_nodes[:-1][coarse_i], 1.0))
        # the compiled kernels' tables, layout in _spline_tables
        node = np.column_stack((t_loc, np.append(t_end, t_loc[-1]), self._dudS, sigma))
        per_span = np.concatenate((coef.reshape(n_spans, 12), q), axis=1)
        parts = ([self._L], s_nodes, node.ravel(), self._rmf.node_normals.ravel(), per_span.ravel())
        self._kf = readonly(np.concatenate(parts))
        self._ki = readonly(np.concatenate(([s_nodes.size, n_spans], span)).astype(np.int64))
        self._freeze()

    @property
    def length(self) -> float:
        return self._L

    @property
    def knot_s(self) -> FloatArray:
        """(N,) normalised arc length s of each waypoint."""
        return self._knot_s

    # ------------------------------------------------------------ helpers
    def _speed(self, k: Any, t: Any) -> FloatArray:
        """‖dr/du‖ on spans k at local t (broadcast) from the quartic ‖r_u‖²."""
        q = self._q[k]  # (..., 5)
        t = np.asarray(t)
        v = q[..., 0] + t * (q[..., 1] + t * (q[..., 2] + t * (q[..., 3] + t * q[..., 4])))
        return np.sqrt(np.maximum(v, 0.0))

    def _gl8(self, k: Any, t0: FloatArray, t1: FloatArray) -> FloatArray:
        """∫_{t0}^{t1} ‖r_u‖ du on spans k (8-point Gauss–Legendre) [m]."""
        tq = t0[:, None] + (t1 - t0)[:, None] * _GL8_U  # (J, 8)
        speed = self._speed(np.asarray(k)[:, None], tq)
        return (speed @ _GL8_WU) * (t1 - t0)

    def _arc_table(self, h: FloatArray, k_sub: int) -> tuple[Any, ...]:
        """Sub-intervals (span (J,), t0 (J,), t1 (J,), length (J,) [m],
        coarse flag (J,)) sorted along the curve: k_sub uniform intervals per
        span, bisected while GL8 on the interval and on its halves differ by
        more than 1e-13 relative (sharp bends), up to _MAX_INTERVALS."""
        n = h.size
        span = np.repeat(np.arange(n), k_sub)
        frac = np.tile(np.arange(k_sub + 1) / k_sub, n).reshape(n, k_sub + 1)
        t0 = (frac[:, :-1] * h[:, None]).ravel()
        t1 = np.where(frac[:, 1:] == 1.0, h[:, None], frac[:, 1:] * h[:, None]).ravel()
        coarse = np.tile(np.arange(k_sub) % max(1, k_sub // 4) == 0, n)
        for _ in range(40):
            tm = 0.5 * (t0 + t1)
            whole = self._gl8(span, t0, t1)
            left, right = self._gl8(span, t0, tm), self._gl8(span, tm, t1)
            bad = np.abs(whole - (left + right)) > 1e-13 * (left + right) + 1e-300
            if not bad.any() or span.size + bad.sum() > _MAX_INTERVALS:
                break
            rep = np.where(bad, 2, 1)
            first = np.cumsum(rep) - rep  # index of each old interval's first part
            span = np.repeat(span, rep)
            new_t0, new_t1 = np.repeat(t0, rep), np.repeat(t1, rep)
            new_coarse = np.zeros(span.size, dtype=bool)
            new_coarse[first] = coarse
            bi = first[bad]
            new_t1[bi] = tm[bad]
            new_t0[bi + 1] = tm[bad]
            t0, t1, coarse = new_t0, new_t1, new_coarse
        return span, t0, t1, self._gl8(span, t0, t1), coarse

    def _ru(self, k: Any, t: Any) -> FloatArray:
        """dr/du (..., 3) on spans k at local parameters t (broadcast)."""
        c = self._coef[k]  # (..., 4, 3)
        tt = np.asarray(t)[..., None]
        return c[..., 1, :] + tt * (2.0 * c[..., 2, :] + 3.0 * tt * c[..., 3, :])

    def _eval(self, s: float) -> tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]]:
        """(r, r_u, r_uu) at clamped scalar s (:func:`_spline_eval`)."""
        return _spline_eval(self._kf, self._ki, s)

    # -------------------------------------------------------------- scalar
    def position(self, s: float) -> FloatArray:
        return np.array(self._eval(clamp_s(s))[0])

    def tangent(self, s: float) -> FloatArray:
        return self.frame_at(s)[1][:, 0].copy()

    def curvature(self, s: float) -> float:
        _, (x, y, z), (p, q, r) = self._eval(clamp_s(s))
        cx, cy, cz = y * r - z * q, z * p - x * r, x * q - y * p
        g = math.sqrt(x * x + y * y + z * z)
        return math.sqrt(cx * cx + cy * cy + cz * cz) / (g * g * g)

    def frame_at(self, s: float) -> tuple[FloatArray, FloatArray]:
        r, R = np.empty(3), np.empty((3, 3))
        _spline_frame(self._kf, self._ki, clamp_s(s), r, R)
        return r, R

    def frame_into(self, s: float, r_out: FloatArray, R_out: FloatArray) -> None:
        _spline_frame(self._kf, self._ki, clamp_s(s), r_out, R_out)

    # ---------------------------------------------------------- vectorised
    def _locate_array(self, s: FloatArray) -> tuple[npt.NDArray[np.intp], FloatArray]:
        """(span (N,), local t (N,)) of u(s) for clamped s (N,); vectorised
        version of :func:`_spline_locate`."""
        sn = self._s_nodes
        j = np.clip(np.searchsorted(sn, s, side="right") - 1, 0, len(sn) - 2)
        k = self._span[j]
        t0, t1 = self._t_loc[j], self._t_end[j]
        ds = sn[j + 1] - sn[j]
        w = (s - sn[j]) / ds
        m0, m1 = self._dudS[j] * ds, self._dudS[j + 1] * ds
        t = hermite(w, t0, m0, t1, m1)
        lo, hi = t0.copy(), t1.copy()
        t = np.where((t >= lo) & (t <= hi), t, lo + w * (hi - lo))
        target = s * self._L - self._sigma[j]
        tol = _NEWTON_TOL * (t1 - t0)
        act = np.arange(s.size)
        for _ in range(_MAX_INV_ITERS):
            ta, t0a, ka = t[act], t0[act], k[act]
            span_t = ta - t0a
            tq = t0a[:, None] + _GL8_U * span_t[:, None]  # (n, 8)
            speed = self._speed(ka[:, None], tq)
            err = (speed @ _GL8_WU) * span_t - target[act]
            pos = err > 0.0
            hi[act[pos]] = ta[pos]
            lo[act[~pos]] = ta[~pos]
            g = self._speed(ka, ta)
            la, ha = lo[act], hi[act]
            tn = np.where(g > 0.0, ta - err / np.where(g > 0.0, g, 1.0), 0.5 * (la + ha))
            tn = np.where((tn >= la) & (tn <= ha), tn, 0.5 * (la + ha))
            t[act] = tn
            act = act[np.abs(tn - ta) > tol[act]]
            if act.size == 0:
                break
        return k, t

    def _derivatives(self, s: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        k, t = self._locate_array(s)
        c = self._coef[k]  # (N, 4, 3)
        tt = t[:, None]
        r = c[:, 0] + tt * (c[:, 1] + tt * (c[:, 2] + tt * c[:, 3]))
        ru = c[:, 1] + tt * (2.0 * c[:, 2] + 3.0 * tt * c[:, 3])
        ruu = 2.0 * c[:, 2] + 6.0 * tt * c[:, 3]
        g2 = np.einsum("ij,ij->i", ru, ru)[:, None]
        up = self._L / np.sqrt(g2)  # du/ds
        upp = -(self._L**2) * np.einsum("ij,ij->i", ru, ruu)[:, None] / (g2 * g2)
        return r, ru * up, ruu * up * up + ru * upp

    def positions(self, s: Any) -> FloatArray:
        k, t = self._locate_array(clamp_s_array(s))
        c = self._coef[k]
        tt = t[:, None]
        return c[:, 0] + tt * (c[:, 1] + tt * (c[:, 2] + tt * c[:, 3]))

    def frames(self, s: Any) -> FloatArray:
        s = clamp_s_array(s)
        k, t = self._locate_array(s)
        ru = self._ru(k, t)
        tan = ru / np.linalg.norm(ru, axis=1)[:, None]
        n = self._rmf.normals(s, tan)
        return np.stack((tan, n, np.cross(tan, n)), axis=-1)

    def _coarse_s(self) -> FloatArray:
        return self._coarse

    def _params(self) -> dict[str, Any]:
        return {"waypoints": self.waypoints.tolist()}
