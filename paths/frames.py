"""Frame utilities: reference normals, plane bases and the rotation-minimising
frame (RMF) table.

The RMF is computed with the *double reflection method* (W. Wang, B. Jüttler,
D. Zheng, Y. Liu, "Computation of rotation minimizing frames", ACM TOG 27(1),
2008) on a dense table of nodes and then, at query time, linearly interpolated
between the two neighbouring nodes, projected onto the plane perpendicular to
the *exact* tangent at the query point and normalised. The result is an
orthonormal, right-handed frame whose normal is continuous in s.

The scalar look-up (:func:`rmf_normal`, with :func:`interval_index` and
:func:`store_frame`) is compiled with numba and inlined into the per-tick
``frame_into`` kernels of :mod:`paths.spline`, :mod:`paths.polyline` (and
:func:`store_frame` into :mod:`paths.helix`). numba's on-disk cache does not
notice edits to these in the kernels that inline them: after changing one, run
``make clean`` (the tests key their own cache on the sources, tests/conftest.py).
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt
from numba import njit

FloatArray = npt.NDArray[np.float64]

#: Below this curvature [1/m] the Frenet normal is considered undefined.
CURVATURE_EPS = 1e-6


@njit(cache=True, inline="always")
def interval_index(a, x):  # pragma: no cover - compiled
    """Index j of the interval a[j] <= x < a[j + 1] of the increasing a (M,), M >= 2,
    clamped to [0, M - 2] (``bisect.bisect_right(a, x) - 1``, clamped)."""
    lo, hi = 0, a.shape[0]
    while lo < hi:
        mid = (lo + hi) // 2
        if x < a[mid]:
            hi = mid
        else:
            lo = mid + 1
    j = lo - 1
    if j < 0:
        return 0
    if j > a.shape[0] - 2:
        return a.shape[0] - 2
    return j


@njit(cache=True, inline="always")
def rmf_normal(s_nodes, normals, s, tx, ty, tz):  # pragma: no cover - compiled
    """Unit RMF normal (nx, ny, nz) at ``s`` from the node table s_nodes (M,) and
    normals (3M,) (the (M, 3) node normals, row-major): linear interpolation
    between the neighbouring nodes, projected ⟂ to the unit tangent (tx, ty, tz)
    and normalised."""
    j = interval_index(s_nodes, s)
    s0 = s_nodes[j]
    w = (s - s0) / (s_nodes[j + 1] - s0)
    a, b = 3 * j, 3 * j + 3
    nx = normals[a] + w * (normals[b] - normals[a])
    ny = normals[a + 1] + w * (normals[b + 1] - normals[a + 1])
    nz = normals[a + 2] + w * (normals[b + 2] - normals[a + 2])
    d = nx * tx + ny * ty + nz * tz
    nx, ny, nz = nx - d * tx, ny - d * ty, nz - d * tz
    nr = math.sqrt(nx * nx + ny * ny + nz * nz)
    return nx / nr, ny / nr, nz / nr


@njit(cache=True, inline="always")
def store_frame(tx, ty, tz, nx, ny, nz, R):  # pragma: no cover - compiled
    """Write the frame [t n b] (columns, b = t x n) into R (3, 3) in place."""
    R[0, 0], R[1, 0], R[2, 0] = tx, ty, tz
    R[0, 1], R[1, 1], R[2, 1] = nx, ny, nz
    R[0, 2] = ty * nz - tz * ny
    R[1, 2] = tz * nx - tx * nz
    R[2, 2] = tx * ny - ty * nx


def reference_normal(t: FloatArray) -> FloatArray:
    """Fixed reference normal for a unit tangent ``t`` (3,).

    The component of world -z perpendicular to ``t``; if ``t`` is (nearly)
    parallel to z, the component of world +x perpendicular to ``t``.
    """
    t = np.asarray(t, dtype=np.float64)
    ref = np.array([0.0, 0.0, -1.0])
    v = ref - float(ref @ t) * t
    if float(np.linalg.norm(v)) < 1e-6:
        ref = np.array([1.0, 0.0, 0.0])
        v = ref - float(ref @ t) * t
    return v / float(np.linalg.norm(v))


def plane_basis(axis: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Orthonormal in-plane basis (e1, e2) for a unit ``axis`` (3,).

    e1 is world +x projected onto the plane (world +y if axis is parallel to x),
    e2 = axis x e1, so (e1, e2, axis) is right-handed. For axis = +z this gives
    e1 = +x, e2 = +y.
    """
    axis = np.asarray(axis, dtype=np.float64)
    ref = np.array([1.0, 0.0, 0.0])
    v = ref - float(ref @ axis) * axis
    if float(np.linalg.norm(v)) < 1e-6:
        ref = np.array([0.0, 1.0, 0.0])
        v = ref - float(ref @ axis) * axis
    e1 = v / float(np.linalg.norm(v))
    e2 = np.cross(axis, e1)
    return e1, e2 / float(np.linalg.norm(e2))


def initial_normal(t0: FloatArray, r2: FloatArray, length: float) -> FloatArray:
    """Initial RMF normal at s = 0.

    ``t0`` (3,) unit tangent, ``r2`` (3,) d²r/ds² w.r.t. normalised s,
    ``length`` [m]. Returns the Frenet normal if the curvature exceeds
    CURVATURE_EPS, otherwise :func:`reference_normal`.
    """
    k = r2 - float(r2 @ t0) * t0  # curvature vector * L²
    kn = float(np.linalg.norm(k))
    if kn / (length * length) > CURVATURE_EPS:
        return k / kn
    return reference_normal(t0)


def frame_matrix(t: FloatArray, n: FloatArray) -> FloatArray:
    """(N, 3, 3) frames with columns t, n, b = t x n from (N, 3) t and n."""
    b = np.cross(t, n)
    return np.stack((t, n, b), axis=-1)


def double_reflection(x: FloatArray, t: FloatArray, n0: FloatArray) -> FloatArray:
    """RMF normals (M, 3) at nodes with positions ``x`` (M, 3) and unit
    tangents ``t`` (M, 3), starting from the unit normal ``n0`` (3,) ⟂ t[0]."""
    xs = x.tolist()
    ts = t.tolist()
    m = len(xs)
    out = [[0.0, 0.0, 0.0]] * m
    rx, ry, rz = (float(v) for v in n0)
    out[0] = [rx, ry, rz]
    for i in range(m - 1):
        xa, xb, ta, tb = xs[i], xs[i + 1], ts[i], ts[i + 1]
        v1x, v1y, v1z = xb[0] - xa[0], xb[1] - xa[1], xb[2] - xa[2]
        c1 = v1x * v1x + v1y * v1y + v1z * v1z
        tlx, tly, tlz = ta
        if c1 > 1e-300:
            f = 2.0 * (v1x * rx + v1y * ry + v1z * rz) / c1
            rx, ry, rz = rx - f * v1x, ry - f * v1y, rz - f * v1z
            f = 2.0 * (v1x * tlx + v1y * tly + v1z * tlz) / c1
            tlx, tly, tlz = tlx - f * v1x, tly - f * v1y, tlz - f * v1z
        v2x, v2y, v2z = tb[0] - tlx, tb[1] - tly, tb[2] - tlz
        c2 = v2x * v2x + v2y * v2y + v2z * v2z
        if c2 > 1e-300:
            f = 2.0 * (v2x * rx + v2y * ry + v2z * rz) / c2
            rx, ry, rz = rx - f * v2x, ry - f * v2y, rz - f * v2z
        # re-orthonormalise against the node tangent (kills round-off drift)
        d = rx * tb[0] + ry * tb[1] + rz * tb[2]
        rx, ry, rz = rx - d * tb[0], ry - d * tb[1], rz - d * tb[2]
        nr = math.sqrt(rx * rx + ry * ry + rz * rz)
        rx, ry, rz = rx / nr, ry / nr, rz / nr
        out[i + 1] = [rx, ry, rz]
    return np.array(out, dtype=np.float64)


class RMFTable:
    """Precomputed RMF normals on strictly increasing nodes ``s_nodes`` (M,).

    Query with :meth:`normal` (scalar, the compiled :func:`rmf_normal`) or
    :meth:`normals` (vectorised). The tangent passed at query time must be the
    exact unit tangent of the curve at that s.
    """

    __slots__ = ("_m", "_n", "_s")

    def __init__(self, s_nodes: FloatArray, x: FloatArray, t: FloatArray, n0: FloatArray) -> None:
        self._s = np.ascontiguousarray(s_nodes, dtype=np.float64)  # (M,)
        self._n = double_reflection(x, t, n0)  # (M, 3)
        self._s.flags.writeable = False
        self._n.flags.writeable = False
        self._m = self._s.size

    @property
    def nodes(self) -> FloatArray:
        """(M,) node parameters s."""
        return self._s

    @property
    def node_normals(self) -> FloatArray:
        """(M, 3) RMF normals at the nodes."""
        return self._n

    def normal(self, s: float, tx: float, ty: float, tz: float) -> tuple[float, float, float]:
        """Unit normal at ``s`` perpendicular to the unit tangent (tx, ty, tz)."""
        nx, ny, nz = rmf_normal(self._s, self._n.reshape(-1), s, tx, ty, tz)
        return float(nx), float(ny), float(nz)

    def normals(self, s: FloatArray, t: FloatArray) -> FloatArray:
        """(N, 3) unit normals at ``s`` (N,) for unit tangents ``t`` (N, 3)."""
        j = np.clip(np.searchsorted(self._s, s, side="right") - 1, 0, self._m - 2)
        s0 = self._s[j]
        w = ((s - s0) / (self._s[j + 1] - s0))[:, None]
        n = self._n[j] + w * (self._n[j + 1] - self._n[j])
        n -= np.einsum("ij,ij->i", n, t)[:, None] * t
        n /= np.linalg.norm(n, axis=1)[:, None]
        return n
