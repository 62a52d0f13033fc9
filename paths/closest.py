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

from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

if TYPE_CHECKING:
    from .base import Path

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.intp]

_NEWTON_ITERS = 64  # max Newton-bisection iterations (bisection needs <= ~55)
_BLOCK_ELEMS = 1 << 16  # (points x chords) elements per work block: 512 kB temporaries stay
# in the cache and are reused; 1 << 21 (16 MB) ran 3x slower (page faults, cache misses)
_CHORDS_PER_BLOCK = 16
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


def _top2_grouped(
    d2: FloatArray, t: FloatArray, idx: IntArray, owner: IntArray, n: int
) -> list[FloatArray]:
    """Per point the best chord and the best chord not within ±2 chords of it.
    Flat inputs of equal length, ``owner`` (0..n-1) sorted ascending and every
    owner present. Returns [i1, t1, d1², i2, t2, d2²] each (n,); i2 = -1 if none."""
    starts = np.searchsorted(owner, np.arange(n))
    pos = np.arange(owner.size)
    res: list[FloatArray] = []
    for _ in range(2):
        mins = np.minimum.reduceat(d2, starts)
        hit = np.where(d2 == mins[owner], pos, owner.size)
        b = np.minimum.reduceat(hit, starts)
        b_ok = np.minimum(b, owner.size - 1)
        res += [np.where(b < owner.size, idx[b_ok], -1), t[b_ok], mins]
        d2 = np.where(np.abs(idx - res[0][owner]) > 2, d2, np.inf)
    return res


def _coarse(q: FloatArray, xg: FloatArray, margin: float) -> tuple[FloatArray, ...]:
    """Candidates for points q (N, 3) on the polyline xg (M, 3):
    (i1, t1, d1², i2, t2, d2²) each (N,)."""
    a, d = xg[:-1], np.diff(xg, axis=0)  # (K, 3)
    k, n = a.shape[0], q.shape[0]
    out: list[Any] = [np.empty(n, dtype=np.intp), np.empty(n), np.empty(n)]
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
    # blocked search: chords grouped into blocks with bounding spheres; a block
    # is examined only if its lower bound beats the best vertex distance
    cb = _CHORDS_PER_BLOCK
    nb = -(-k // cb)
    pad = nb * cb - k
    a_p = np.concatenate((a, np.repeat(a[-1:], pad, axis=0)))
    d_p = np.concatenate((d, np.zeros((pad, 3))))
    ends = np.concatenate((xg, np.repeat(xg[-1:], pad, axis=0)))  # (nb*cb+1, 3)
    blk = np.stack([ends[i * cb : i * cb + cb + 1] for i in range(nb)])  # (nb, cb+1, 3)
    centre = blk.mean(axis=1)  # (nb, 3)
    rad = np.linalg.norm(blk - centre[:, None, :], axis=2).max(axis=1)  # (nb,)
    vert = xg[:: max(1, cb // 4)]  # upper-bound vertices (curve points)
    step = max(1, _BLOCK_ELEMS // max(nb, vert.shape[0], cb * 4))
    cc, vv = _dot(centre, centre), _dot(vert, vert)
    for lo in range(0, n, step):
        qb = q[lo : lo + step]
        b = qb.shape[0]
        qq = _dot(qb, qb)[:, None]
        ub = np.sqrt(np.maximum(qq - 2 * qb @ vert.T + vv, 0).min(axis=1))
        dc = np.sqrt(np.maximum(qq - 2 * qb @ centre.T + cc, 0))
        pi, bi = np.nonzero(dc - rad <= (ub + margin + 1e-12)[:, None])  # sorted by pi
        ci = (bi[:, None] * cb + np.arange(cb)).ravel()  # chord indices
        pp = np.repeat(pi, cb)
        qa = qb[pp] - a_p[ci]
        dv = d_p[ci]
        ddv = np.maximum(_dot(dv, dv), 1e-300)
        t = np.clip(_dot(qa, dv) / ddv, 0.0, 1.0)
        e = qa - t[:, None] * dv
        res = _top2_grouped(_dot(e, e), t, np.minimum(ci, k - 1), pp, b)
        for o, r in zip(out, res, strict=True):
            o[lo : lo + b] = r
    return tuple(out)


def _newton(
    path: Path,
    p: FloatArray,
    s: FloatArray,
    lo_hi: tuple[FloatArray, FloatArray],
    node_derivs: tuple[FloatArray, FloatArray, FloatArray, IntArray, IntArray],
) -> FloatArray:
    """Minimise ‖r(s) - p‖ on [lo, hi] (N,) for points p (N, 3), starting at s.

    Root finding on f(s) = (r - p)·r' with a Newton–bisection hybrid: the
    bracket [a, b] is shrunk so that f(a) < 0 <= f(b) whenever f changes sign
    on [lo, hi] (otherwise plain clamped Newton). The best iterate, including
    the bracket ends, is returned (N,). ``node_derivs`` = (r, r', r'') at the
    coarse nodes and the node indices of lo and hi."""
    lo, hi = lo_hi
    n = s.size
    best_s = s.copy()
    best_d2 = np.full(n, np.inf)

    def evaluate(
        idx: IntArray, x: FloatArray, nodes: IntArray | None = None
    ) -> tuple[FloatArray, FloatArray]:
        if nodes is None:
            r, r1, r2 = path._derivatives(x)
        else:
            r, r1, r2 = (v[nodes] for v in node_derivs[:3])
        e = r - p[idx]
        d2 = _dot(e, e)
        better = d2 < best_d2[idx]
        best_s[idx[better]] = x[better]
        best_d2[idx[better]] = d2[better]
        g = _dot(r1, r1)
        return _dot(e, r1), np.where(g + _dot(e, r2) > 1e-12 * g, g + _dot(e, r2), 0.0)

    allidx = np.arange(n)
    f_lo, _ = evaluate(allidx, lo, node_derivs[3])
    f_hi, _ = evaluate(allidx, hi, node_derivs[4])
    bracketed = (f_lo < 0.0) & (f_hi >= 0.0)
    a, b = lo.copy(), hi.copy()
    x = np.clip(s, lo, hi)
    act = allidx
    for _ in range(_NEWTON_ITERS):
        f, fp = evaluate(act, x[act])
        br = bracketed[act]
        neg = br & (f < 0.0)
        a[act[neg]] = x[act[neg]]
        b[act[br & ~neg]] = x[act[br & ~neg]]
        aa, bb, xa = a[act], b[act], x[act]
        ok = fp > 0.0
        step = np.where(ok, -f / np.where(ok, fp, 1.0), 0.0)
        new = xa + step
        inside = (new > aa) & (new < bb)
        mid = 0.5 * (aa + bb)
        new = np.where(br, np.where(ok & inside, new, mid), np.clip(new, lo[act], hi[act]))
        new = np.where(~br & ~ok, np.clip(xa - np.sign(f) * 0.25 * (bb - aa), aa, bb), new)
        x[act] = new
        done = (np.abs(new - xa) <= 1e-15) | (br & (bb - aa <= 1e-15))
        act = act[~done]
        if act.size == 0:
            break
    if act.size:
        evaluate(act, x[act])
    return best_s


def closest(path: Path, points: FloatArray) -> tuple[FloatArray, FloatArray]:
    """(s (N,), distance (N,) [m]) of the closest curve point for points (N, 3)."""
    n = points.shape[0]
    if n == 0:
        return np.zeros(0), np.zeros(0)
    sg = path._coarse_s()  # (M,)
    xg = path.positions(sg)  # (M, 3)
    origin = xg.mean(axis=0)
    # max deviation of the curve from its chords (at the chord mid-parameters)
    mid = path.positions(0.5 * (sg[1:] + sg[:-1]))
    dev = float(np.linalg.norm(mid - 0.5 * (xg[1:] + xg[:-1]), axis=1).max())
    margin = 4.0 * dev + 1e-9
    i1, t1, e1, i2, t2, e2 = _coarse(points - origin, xg - origin, margin)
    k = sg.size - 1
    keep = (i2 >= 0) & (np.sqrt(np.maximum(e2, 0.0)) <= np.sqrt(np.maximum(e1, 0.0)) + margin)
    pt = np.concatenate((np.arange(n), np.flatnonzero(keep)))
    ci = np.concatenate((i1, i2[keep])).astype(np.intp)
    tc = np.concatenate((t1, t2[keep]))
    s0 = sg[ci] + tc * (sg[ci + 1] - sg[ci])
    j_lo, j_hi = np.maximum(ci - 1, 0), np.minimum(ci + 2, k)
    nd = path._derivatives(sg)
    s_ref = _newton(path, points[pt], s0, (sg[j_lo], sg[j_hi]), (*nd, j_lo, j_hi))
    pt = np.concatenate((pt, np.arange(n), np.arange(n)))
    cand = np.concatenate((s_ref, np.zeros(n), np.ones(n)))
    dist = np.linalg.norm(path.positions(cand) - points[pt], axis=1)
    order = np.lexsort((dist, pt))
    first = order[np.searchsorted(pt[order], np.arange(n))]
    return cand[first], dist[first]
