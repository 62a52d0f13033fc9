"""Vectorised closest-point search on a path (paper eq. 23).

1. Coarse: the path is sampled at ``path._coarse_s()`` (M,) and each query
   point is projected onto every chord of that polyline (for many chords the
   chords are grouped into blocks with bounding spheres and only blocks whose
   lower bound beats the best upper bound are examined). The best chord and
   the best chord not adjacent to it are kept as candidates (the second only
   if it is within a margin of the best).
2. Refine: safeguarded Newton on f(s) = (r(s) - p)·r'(s) inside the bracket
   of the candidate chord and its neighbours, keeping the best iterate.
3. The end points s = 0 and s = 1 are always candidates.
The returned distances are evaluated exactly at the returned s.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
import numpy.typing as npt

if TYPE_CHECKING:
    from .base import Path

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.intp]

_NEWTON_ITERS = 12  # max safeguarded Newton iterations
_BLOCK_ELEMS = 1 << 21  # target (points x chords) elements per work block
_CHORDS_PER_BLOCK = 32
_BRUTE_MAX_CHORDS = 256


def _dot(a: FloatArray, b: FloatArray) -> FloatArray:
    return np.einsum("...j,...j->...", a, b)


def _brute(q: FloatArray, a: FloatArray, d: FloatArray) -> tuple[FloatArray, ...]:
    """Chord distances² (B, K) and chord parameters (B, K) for points q (B, 3)."""
    dd = np.maximum(_dot(d, d), 1e-300)
    w = q @ d.T - _dot(a, d)  # (B, K) (q - a)·d
    t = np.clip(w / dd, 0.0, 1.0)
    d2 = (_dot(q, q)[:, None] - 2.0 * (q @ a.T) + _dot(a, a)) + t * (t * dd - 2.0 * w)
    return d2, t


def _top2(
    d2: FloatArray, t: FloatArray, idx: IntArray, owner: IntArray, n: int
) -> tuple[IntArray, FloatArray, FloatArray, IntArray, FloatArray, FloatArray]:
    """Per point (``owner``, 0..n-1) the best chord and the best chord not
    within ±2 chords of it. Flat inputs of equal length. Returns
    (i1, t1, d1, i2, t2, d2) each (n,); i2 = -1 if none."""
    order = np.lexsort((d2, owner))
    own_s = owner[order]
    first = np.searchsorted(own_s, np.arange(n))
    b = order[first]
    i1, t1, e1 = idx[b], t[b], d2[b]
    far = np.abs(idx - i1[owner]) > 2
    d2f = np.where(far, d2, np.inf)
    order = np.lexsort((d2f, owner))
    b = order[np.searchsorted(owner[order], np.arange(n))]
    i2 = np.where(np.isfinite(d2f[b]), idx[b], -1)
    return i1, t1, e1, i2, t[b], d2f[b]


def _coarse(q: FloatArray, xg: FloatArray) -> tuple[FloatArray, ...]:
    """Candidates for points q (N, 3) on the polyline xg (M, 3):
    (i1, t1, d1², i2, t2, d2²) each (N,)."""
    a, d = xg[:-1], np.diff(xg, axis=0)  # (K, 3)
    k, n = a.shape[0], q.shape[0]
    out = [np.empty(n, dtype=np.intp), np.empty(n), np.empty(n)]
    out += [np.empty(n, dtype=np.intp), np.empty(n), np.empty(n)]
    if k <= _BRUTE_MAX_CHORDS:
        step = max(1, _BLOCK_ELEMS // k)
        cols = np.arange(k)
        for lo in range(0, n, step):
            d2, t = _brute(q[lo : lo + step], a, d)
            rows = np.arange(d2.shape[0])
            i1 = np.argmin(d2, axis=1)
            res = [i1, t[rows, i1], d2[rows, i1]]
            d2[np.abs(cols[None, :] - i1[:, None]) <= 2] = np.inf
            i2 = np.argmin(d2, axis=1)
            e2 = d2[rows, i2]
            res += [np.where(np.isfinite(e2), i2, -1), t[rows, i2], e2]
            for o, r in zip(out, res, strict=True):
                o[lo : lo + rows.size] = r
        return tuple(out)
    # blocked search with bounding spheres
    cb = _CHORDS_PER_BLOCK
    nb = -(-k // cb)
    pad = nb * cb - k
    a_p = np.concatenate((a, np.repeat(a[-1:], pad, axis=0)))
    d_p = np.concatenate((d, np.repeat(d[-1:], pad, axis=0)))
    ends = np.concatenate((xg, np.repeat(xg[-1:], pad, axis=0)))  # (nb*cb+1, 3)
    blk = np.stack([ends[i * cb : i * cb + cb + 1] for i in range(nb)])  # (nb, cb+1, 3)
    centre = blk.mean(axis=1)  # (nb, 3)
    rad = np.linalg.norm(blk - centre[:, None, :], axis=2).max(axis=1)  # (nb,)
    margin = 0.5 * float(np.sqrt(_dot(d, d)).max())
    step = max(1, _BLOCK_ELEMS // max(nb, cb * 8))
    for lo in range(0, n, step):
        qb = q[lo : lo + step]
        b = qb.shape[0]
        dc = np.sqrt(
            np.maximum(_dot(qb, qb)[:, None] - 2 * qb @ centre.T + _dot(centre, centre), 0)
        )
        ub = (dc + rad).min(axis=1)
        pi, bi = np.nonzero(dc - rad <= (ub + margin)[:, None])  # candidate pairs
        ci = (bi[:, None] * cb + np.arange(cb)).ravel()  # chord indices
        pp = np.repeat(pi, cb)
        qa = qb[pp] - a_p[ci]
        dv = d_p[ci]
        ddv = np.maximum(_dot(dv, dv), 1e-300)
        t = np.clip(_dot(qa, dv) / ddv, 0.0, 1.0)
        e = qa - t[:, None] * dv
        res = _top2(_dot(e, e), t, np.minimum(ci, k - 1), pp, b)
        for o, r in zip(out, res, strict=True):
            o[lo : lo + b] = r
    return tuple(out)


def _newton(path: Path, p: FloatArray, s: FloatArray, lo: FloatArray, hi: FloatArray) -> FloatArray:
    """Safeguarded Newton for min ‖r(s) - p‖ on [lo, hi] (N,); p (N, 3).
    Returns the best iterate (N,); converged entries are dropped early."""
    best_s = s.copy()
    best_d2 = np.full(s.shape, np.inf)
    act = np.arange(s.size)
    s = s.copy()
    for it in range(_NEWTON_ITERS + 1):
        r, r1, r2 = path._derivatives(s[act])
        e = r - p[act]
        d2 = _dot(e, e)
        better = d2 < best_d2[act]
        best_s[act[better]] = s[act[better]]
        best_d2[act[better]] = d2[better]
        if it == _NEWTON_ITERS:
            break
        f = _dot(e, r1)
        g = _dot(r1, r1)
        fp = g + _dot(e, r2)
        width = hi[act] - lo[act]
        safe = fp > 1e-12 * g
        step = np.where(safe, -f / np.where(safe, fp, 1.0), -np.sign(f) * 0.25 * width)
        new = np.clip(s[act] + step, lo[act], hi[act])
        moved = np.abs(new - s[act]) > 1e-15
        s[act] = new
        act = act[moved]
        if act.size == 0:
            break
    return best_s


def closest(path: Path, points: FloatArray) -> tuple[FloatArray, FloatArray]:
    """(s (N,), distance (N,) [m]) of the closest curve point for points (N, 3)."""
    n = points.shape[0]
    if n == 0:
        return np.zeros(0), np.zeros(0)
    sg = path._coarse_s()  # (M,)
    xg = path.positions(sg)  # (M, 3)
    origin = xg.mean(axis=0)
    i1, t1, e1, i2, t2, e2 = _coarse(points - origin, xg - origin)
    k = sg.size - 1
    margin = 0.5 * float(np.linalg.norm(np.diff(xg, axis=0), axis=1).max())
    keep = (i2 >= 0) & (np.sqrt(e2) <= np.sqrt(e1) + margin)
    pt = np.concatenate((np.arange(n), np.flatnonzero(keep)))
    ci = np.concatenate((i1, i2[keep])).astype(np.intp)
    tc = np.concatenate((t1, t2[keep]))
    s0 = sg[ci] + tc * (sg[ci + 1] - sg[ci])
    s_lo = sg[np.maximum(ci - 1, 0)]
    s_hi = sg[np.minimum(ci + 2, k)]
    s_ref = _newton(path, points[pt], s0, s_lo, s_hi)
    pt = np.concatenate((pt, np.arange(n), np.arange(n)))
    cand = np.concatenate((s_ref, np.zeros(n), np.ones(n)))
    dist = np.linalg.norm(path.positions(cand) - points[pt], axis=1)
    order = np.lexsort((dist, pt))
    first = order[np.searchsorted(pt[order], np.arange(n))]
    return cand[first], dist[first]
