"""Natural C² cubic spline through waypoints, re-parameterised by arc length.

Knots u_k are the cumulative chord lengths [m]; the second derivatives at the
waypoints solve the natural-end (r'' = 0 at both ends) tridiagonal system.

Arc-length parameterisation: every span is split into K u-uniform
sub-intervals ("nodes"); the arc length of each sub-interval is integrated by
8-point Gauss–Legendre quadrature. For a query s, u(s) is first estimated by
cubic Hermite interpolation of the node table (u_j, du/ds_j) and then refined
by one Newton step on σ(u) - sL = 0, where σ(u) = σ_j + ∫_{u_j}^u ‖r_u‖ du is
evaluated with 4-point Gauss–Legendre over the (short) remaining interval.
This gives u(s) to ~machine precision, so ‖dr/ds‖ = L to ~1e-12 relative.
The frame is a rotation-minimising frame on the node table (see
:mod:`paths.frames`); with natural end conditions the curvature at s = 0 is
zero, so the initial normal is the world -z reference normal.
"""

from __future__ import annotations

import math
from bisect import bisect_right
from typing import Any

import numpy as np
import numpy.typing as npt

from ._validate import FloatArray, as_points, readonly
from .base import Path, clamp_s, clamp_s_array, scalar_frame
from .frames import RMFTable, initial_normal

_GL8_X, _GL8_W = np.polynomial.legendre.leggauss(8)
_GL4_X, _GL4_W = np.polynomial.legendre.leggauss(4)
_GL4 = list(zip(((_GL4_X + 1.0) / 2.0).tolist(), (_GL4_W / 2.0).tolist(), strict=True))
_MAX_NODES = 1 << 17  # cap on the node-table size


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
        self._coef_list = [tuple(tuple(c) for c in span) for span in coef.tolist()]
        k_sub = max(4, min(16, _MAX_NODES // n_spans))
        self._K = k_sub
        h = np.diff(knots)
        # node table: span index, local t, u for every node (n*K + 1)
        span = np.repeat(np.arange(n_spans), k_sub)
        t_loc = np.tile(np.arange(k_sub) / k_sub, n_spans) * h[span]
        span = np.append(span, n_spans - 1)
        t_loc = np.append(t_loc, h[-1])
        # end t of every sub-interval (span k ends exactly at h_k)
        t_end = np.where(span[1:] == span[:-1], t_loc[1:], h[span[:-1]])  # (n*K,)
        dt = t_end - t_loc[:-1]
        # arc length of every sub-interval, 8-point Gauss–Legendre
        tq = t_loc[:-1, None] + dt[:, None] * (_GL8_X + 1.0) / 2.0  # (n*K, 8)
        speed = np.linalg.norm(self._ru(span[:-1, None], tq), axis=-1)  # (n*K, 8)
        sub_len = (speed @ _GL8_W) * dt / 2.0
        sigma = np.concatenate(([0.0], np.cumsum(sub_len)))
        self._L = float(sigma[-1])
        s_nodes = sigma / self._L
        s_nodes[-1] = 1.0
        self._s_nodes = readonly(s_nodes)  # (n*K+1,)
        self._span = span
        self._t_loc = readonly(t_loc)
        g = np.linalg.norm(self._ru(span, t_loc), axis=-1)
        self._dudS = readonly(self._L / g)  # du/ds at nodes [m]
        self._s_list: list[float] = s_nodes.tolist()
        self._t_list: list[float] = t_loc.tolist()
        self._du_list: list[float] = self._dudS.tolist()
        self._span_list: list[int] = span.tolist()
        self._t_end = readonly(t_end)
        self._t_end_list: list[float] = t_end.tolist()
        self._knot_s = readonly(s_nodes[::k_sub].copy())
        x, r1, r2 = self._derivatives(s_nodes)
        tan = r1 / np.linalg.norm(r1, axis=1)[:, None]
        self._rmf = RMFTable(s_nodes, x, tan, initial_normal(tan[0], r2[0], self._L))
        step = max(1, k_sub // 4)
        cs = s_nodes[::step]
        self._coarse = readonly(cs if cs[-1] == 1.0 else np.append(cs, 1.0))
        self._freeze()

    @property
    def length(self) -> float:
        return self._L

    @property
    def knot_s(self) -> FloatArray:
        """(N,) normalised arc length s of each waypoint."""
        return self._knot_s

    # ------------------------------------------------------------ helpers
    def _ru(self, k: Any, t: Any) -> FloatArray:
        """dr/du (..., 3) on spans k at local parameters t (broadcast)."""
        c = self._coef[k]  # (..., 4, 3)
        tt = np.asarray(t)[..., None]
        return c[..., 1, :] + tt * (2.0 * c[..., 2, :] + 3.0 * tt * c[..., 3, :])

    def _locate(self, s: float) -> tuple[int, float]:
        """(span, local t) of u(s) for clamped scalar s."""
        sl = self._s_list
        j = bisect_right(sl, s) - 1
        if j < 0:
            j = 0
        elif j >= len(sl) - 1:
            j = len(sl) - 2
        k = self._span_list[j]
        s0, s1 = sl[j], sl[j + 1]
        ds = s1 - s0
        w = (s - s0) / ds
        t0, t1 = self._t_list[j], self._t_end_list[j]
        m0, m1 = self._du_list[j] * ds, self._du_list[j + 1] * ds
        w2, w3 = w * w, w * w * w
        t = (
            (2 * w3 - 3 * w2 + 1) * t0
            + (w3 - 2 * w2 + w) * m0
            + (-2 * w3 + 3 * w2) * t1
            + (w3 - w2) * m1
        )
        # one Newton step on sigma(t) = s L (4-point Gauss–Legendre)
        _, b, c, d = self._coef_list[k]
        span_t = t - t0
        acc = 0.0
        for x, wt in _GL4:
            tq = t0 + x * span_t
            acc += wt * _speed(b, c, d, tq)
        sig_err = (s0 * self._L + acc * span_t) - s * self._L
        return k, t - sig_err / _speed(b, c, d, t)

    def _eval(self, s: float) -> tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]]:
        """(r, r_u, r_uu) at clamped scalar s."""
        k, t = self._locate(s)
        a, b, c, d = self._coef_list[k]
        r = tuple(a[i] + t * (b[i] + t * (c[i] + t * d[i])) for i in range(3))
        ru = tuple(b[i] + t * (2.0 * c[i] + 3.0 * t * d[i]) for i in range(3))
        ruu = tuple(2.0 * c[i] + 6.0 * t * d[i] for i in range(3))
        return r, ru, ruu

    # -------------------------------------------------------------- scalar
    def position(self, s: float) -> FloatArray:
        return np.array(self._eval(clamp_s(s))[0])

    def tangent(self, s: float) -> FloatArray:
        ru = self._eval(clamp_s(s))[1]
        g = math.sqrt(ru[0] ** 2 + ru[1] ** 2 + ru[2] ** 2)
        return np.array((ru[0] / g, ru[1] / g, ru[2] / g))

    def curvature(self, s: float) -> float:
        _, (x, y, z), (p, q, r) = self._eval(clamp_s(s))
        cx, cy, cz = y * r - z * q, z * p - x * r, x * q - y * p
        g = math.sqrt(x * x + y * y + z * z)
        return math.sqrt(cx * cx + cy * cy + cz * cz) / (g * g * g)

    def frame_at(self, s: float) -> tuple[FloatArray, FloatArray]:
        s = clamp_s(s)
        r, ru, _ = self._eval(s)
        g = math.sqrt(ru[0] ** 2 + ru[1] ** 2 + ru[2] ** 2)
        t = (ru[0] / g, ru[1] / g, ru[2] / g)
        n = self._rmf.normal(s, t[0], t[1], t[2])
        return scalar_frame(r[0], r[1], r[2], t, n)

    # ---------------------------------------------------------- vectorised
    def _locate_array(self, s: FloatArray) -> tuple[npt.NDArray[np.intp], FloatArray]:
        """(span (N,), local t (N,)) of u(s) for clamped s (N,)."""
        sn = self._s_nodes
        j = np.clip(np.searchsorted(sn, s, side="right") - 1, 0, len(sn) - 2)
        k = self._span[j]
        t0 = self._t_loc[j]
        t1 = self._t_end[j]
        ds = sn[j + 1] - sn[j]
        w = (s - sn[j]) / ds
        m0, m1 = self._dudS[j] * ds, self._dudS[j + 1] * ds
        w2, w3 = w * w, w * w * w
        t = (
            (2 * w3 - 3 * w2 + 1) * t0
            + (w3 - 2 * w2 + w) * m0
            + (-2 * w3 + 3 * w2) * t1
            + (w3 - w2) * m1
        )
        span_t = t - t0
        tq = t0[:, None] + ((_GL4_X + 1.0) / 2.0) * span_t[:, None]  # (N, 4)
        speed = np.linalg.norm(self._ru(k[:, None], tq), axis=-1)
        sig_err = sn[j] * self._L + (speed @ (_GL4_W / 2.0)) * span_t - s * self._L
        t = t - sig_err / np.linalg.norm(self._ru(k, t), axis=-1)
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


def _speed(b: Any, c: Any, d: Any, t: float) -> float:
    """‖dr/du‖ of one span at local t (b, c, d coefficient triples)."""
    x = b[0] + t * (2.0 * c[0] + 3.0 * t * d[0])
    y = b[1] + t * (2.0 * c[1] + 3.0 * t * d[1])
    z = b[2] + t * (2.0 * c[2] + 3.0 * t * d[2])
    return math.sqrt(x * x + y * y + z * z)
