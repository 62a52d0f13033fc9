"""Geometry tests for the paths package (seeded, explicit tolerances)."""

from __future__ import annotations

import math
from bisect import bisect_right

import numpy as np
import pytest

from paths import (
    BUILTIN_PATHS,
    Circle,
    Helix,
    Line,
    Path,
    PathError,
    Polyline,
    Spline,
    paper_helix,
    paper_line,
)

# A polyline with straight parts, a corner in a non-horizontal plane and a
# corner whose segment is too short for the requested radius.
POLY_PTS = [[0, 0, 0], [0.3, 0, 0], [0.3, 0.2, 0.05], [0.5, 0.2, 0.2], [0.52, 0.2, 0.2]]
# A spline with an inflection (S shape) followed by a straight part.
SPLINE_PTS = [
    [0.0, 0.0, 0.0],
    [0.1, 0.05, 0.0],
    [0.2, 0.0, 0.02],
    [0.3, -0.05, 0.0],
    [0.4, 0.0, 0.0],
    [0.5, 0.0, 0.0],
    [0.6, 0.0, 0.0],
    [0.7, 0.0, 0.0],
]


def all_paths() -> list[Path]:
    return [
        paper_line(),
        Line((0, 0, 0), (0, 0, 1)),  # t ∥ z: reference falls back to +x
        Circle((0.1, 0.2, 0.3), 0.15, normal=(1, 1, 0), start_angle=0.3, turns=1.25),
        paper_helix(),
        Helix((0, 0, 0), 0.2, 1.5, -0.1, start_angle=1.0, axis=(0, 1, 1)),
        Polyline(POLY_PTS, 0.08),
        Spline(SPLINE_PTS),
    ]


IDS = ["line", "line-z", "circle", "helix", "helix-tilted", "polyline", "spline"]


@pytest.fixture(params=range(len(IDS)), ids=IDS)
def path(request: pytest.FixtureRequest) -> Path:
    return all_paths()[request.param]


def angles(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    c = np.clip(np.einsum("ij,ij->i", a, b), -1.0, 1.0)
    return np.arccos(c)


# ------------------------------------------------------------------ generic
def test_frames_orthonormal_right_handed(path: Path) -> None:
    s = np.random.default_rng(1).uniform(0, 1, 200)
    F = path.frames(s)
    eye = np.broadcast_to(np.eye(3), F.shape)
    assert np.allclose(np.transpose(F, (0, 2, 1)) @ F, eye, atol=1e-12)
    assert np.allclose(np.linalg.det(F), 1.0, atol=1e-12)
    for si, Fi in zip(s[:20], F[:20], strict=True):
        r, R = path.frame_at(float(si))
        assert np.allclose(R, Fi, atol=1e-12)
        assert np.allclose(r, path.position(float(si)), atol=1e-15)
        assert np.allclose(R[:, 0], path.tangent(float(si)), atol=1e-15)


def test_frame_into_equals_frame_at(path: Path) -> None:
    """The per-tick form (into caller buffers, reused) gives frame_at's values exactly,
    clamps s the same way and refuses NaN."""
    r_out, R_out = np.full(3, np.nan), np.full((3, 3), np.nan)
    for si in [*np.random.default_rng(7).uniform(0, 1, 50), -0.5, 0.0, 1.0, 1.5]:
        path.frame_into(float(si), r_out, R_out)
        r, R = path.frame_at(float(si))
        np.testing.assert_array_equal(r_out, r)
        np.testing.assert_array_equal(R_out, R)
    with pytest.raises(ValueError):
        path.frame_into(float("nan"), r_out, R_out)


def test_scalar_matches_vectorised(path: Path) -> None:
    s = np.random.default_rng(2).uniform(0, 1, 50)
    P = path.positions(s)
    for si, pi in zip(s, P, strict=True):
        assert np.allclose(path.position(float(si)), pi, atol=1e-14)


def test_numerical_derivative_is_L_times_tangent(path: Path) -> None:
    rng = np.random.default_rng(3)
    h = 1e-6
    for s in rng.uniform(0.01, 0.99, 30):
        d = (path.position(s + h) - path.position(s - h)) / (2 * h)
        assert np.allclose(d, path.length * path.tangent(s), atol=1e-6 * path.length)


def test_clamping(path: Path) -> None:
    assert np.allclose(path.position(-3.0), path.position(0.0))
    assert np.allclose(path.position(7.0), path.position(1.0))
    assert np.allclose(path.positions([-1.0, 2.0]), path.positions([0.0, 1.0]))
    with pytest.raises(ValueError):
        path.position(float("nan"))


def test_sample(path: Path) -> None:
    pts = path.sample(11)
    assert pts.shape == (11, 3)
    assert np.allclose(pts[0], path.position(0.0)) and np.allclose(pts[-1], path.position(1.0))


def test_immutable(path: Path) -> None:
    with pytest.raises(AttributeError):
        path.name = "other"  # type: ignore[misc]


def test_normals_continuous(path: Path) -> None:
    s = np.linspace(0, 1, 20001)
    n = path.frames(s)[:, :, 1]
    assert angles(n[1:], n[:-1]).max() < math.radians(0.5)


def test_distance_offsets_along_normal_plane(path: Path) -> None:
    rng = np.random.default_rng(4)
    s = rng.uniform(0.02, 0.98, 300)
    F = path.frames(s)
    kmax = max(path.curvature(float(x)) for x in np.linspace(0, 1, 2001))
    dmax = 0.02 if kmax == 0 else min(0.02, 0.3 / kmax)
    d = rng.uniform(0, dmax, s.size)
    ang = rng.uniform(0, 2 * np.pi, s.size)
    off = np.cos(ang)[:, None] * F[:, :, 1] + np.sin(ang)[:, None] * F[:, :, 2]
    pts = path.positions(s) + d[:, None] * off
    got = path.distance_to(pts)
    assert np.abs(got - d).max() < 1e-7
    # exactly along n too
    pts_n = path.positions(s) + d[:, None] * F[:, :, 1]
    assert np.abs(path.distance_to(pts_n) - d).max() < 1e-7
    cs = path.closest_s(pts_n)
    assert np.allclose(path.positions(cs), path.positions(s), atol=1e-6)


END_PATHS = [
    paper_line(),
    Circle((0.1, 0.2, 0.3), 0.15, start_angle=0.25, turns=0.75),
    paper_helix(),
    Polyline(POLY_PTS, 0.08),
    Spline(SPLINE_PTS),
]


@pytest.mark.parametrize("path", END_PATHS, ids=["line", "arc", "helix", "poly", "spline"])
def test_distance_beyond_ends(path: Path) -> None:
    """Points behind the start / beyond the goal along the end tangents measure
    to the end points (for a self-overlapping curve this would not hold)."""
    rng = np.random.default_rng(5)
    for s_end, sign in ((0.0, -1.0), (1.0, 1.0)):
        r, R = path.frame_at(s_end)
        d = rng.uniform(0.001, 0.05, 20)
        pts = r + sign * d[:, None] * R[:, 0]
        assert np.abs(path.distance_to(pts) - d).max() < 1e-7
        assert np.allclose(path.closest_s(pts), s_end, atol=1e-9)


def test_distance_on_curve_is_zero(path: Path) -> None:
    s = np.random.default_rng(6).uniform(0, 1, 500)
    assert path.distance_to(path.positions(s)).max() < 1e-7
    assert path.distance_to(path.position(0.3)).shape == (1,)


def _brute_distance(path: Path, pts: np.ndarray, n: int) -> np.ndarray:
    """(N,) distance from each point (N, 3) to the nearest of n evenly spaced curve samples."""
    dense = path.positions(np.linspace(0, 1, n))  # (n, 3)
    c = dense.mean(0)
    q, x = pts - c, dense - c
    d2 = (q * q).sum(1)[:, None] - 2 * q @ x.T + (x * x).sum(1)
    return np.sqrt(np.maximum(d2.min(1), 0.0))


def test_distance_against_brute_force(path: Path) -> None:
    rng = np.random.default_rng(7)
    coarse = path.sample(200)
    pts = rng.uniform(coarse.min(0) - 0.1, coarse.max(0) + 0.1, (100, 3))
    brute = _brute_distance(path, pts, 100001)
    got = path.distance_to(pts)
    assert np.all(got <= brute + 1e-9)
    assert np.all(brute - got < 1e-5)  # dense grid spacing ~ L / 1e5


def test_distance_does_not_depend_on_the_work_block_size(
    path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The coarse search works on blocks of points (paths.closest._BLOCK_ELEMS, sized for
    speed): blocks of one point, of a few points and all points at once give the same
    distances to 1e-12 m (points near and far, more than one block's worth), each attained
    at its returned s. (The s themselves may differ where two are equally close, as on an
    overlapping circle, or by ~1e-10 where the distance is flat in s.)"""
    import paths.closest as closest_mod

    rng = np.random.default_rng(8)
    s = rng.uniform(0, 1, 3000)
    pts = path.positions(s) + rng.normal(0, 0.01, (s.size, 3))
    dists = []
    for elems in (1, 1 << 10, 1 << 30):
        monkeypatch.setattr(closest_mod, "_BLOCK_ELEMS", elems)
        cs, d = path._closest(pts)
        assert np.abs(np.linalg.norm(path.positions(cs) - pts, axis=1) - d).max() < 1e-12
        dists.append(d)
    for d in dists[1:]:
        assert np.abs(d - dists[0]).max() < 1e-12


# ------------------------------------------------------------------ helix
def test_helix_closed_forms() -> None:
    o, R, n, b0 = np.array([0.24, 0.45, 0.15]), 0.1, 2.0, 0.05
    h = Helix(o, R, n, b0)
    assert h.length == pytest.approx(n * math.hypot(2 * math.pi * R, b0), rel=1e-15)
    c = b0 / (2 * math.pi)
    w = math.hypot(R, c)
    for s in np.random.default_rng(8).uniform(0, 1, 50):
        ph = 2 * math.pi * n * s
        exp_r = o + np.array([R * math.cos(ph), R * math.sin(ph), n * b0 * s])
        r, F = h.frame_at(s)
        assert np.allclose(r, exp_r, atol=1e-15)
        t = np.array([-R * math.sin(ph), R * math.cos(ph), c]) / w
        nn = np.array([-math.cos(ph), -math.sin(ph), 0.0])
        assert np.allclose(F[:, 0], t, atol=1e-14)
        assert np.allclose(F[:, 1], nn, atol=1e-14)
        assert np.allclose(F[:, 2], np.cross(t, nn), atol=1e-14)
        axis_pt = np.array([o[0], o[1], r[2]])
        to_axis = (axis_pt - r) / np.linalg.norm(axis_pt - r)
        assert np.allclose(F[:, 1], to_axis, atol=1e-12)
        assert np.allclose(F.T @ F, np.eye(3), atol=1e-14)
        assert np.linalg.det(F) == pytest.approx(1.0, abs=1e-14)
        assert h.curvature(s) == pytest.approx(R / (R * R + c * c), rel=1e-12)


def test_builtins() -> None:
    assert set(BUILTIN_PATHS) == {"paper-line", "paper-helix"}
    with pytest.raises(TypeError):
        BUILTIN_PATHS["x"] = paper_line  # type: ignore[index]
    line = BUILTIN_PATHS["paper-line"]()
    assert np.allclose(line.position(0), [0.34, 0.45, 0.15])
    assert np.allclose(line.position(1), [0.0, 0.6, 0.15])
    assert BUILTIN_PATHS["paper-helix"]().length == pytest.approx(
        2 * math.hypot(0.2 * math.pi, 0.05)
    )


# ------------------------------------------------------------------ circle / line
def test_circle_closed_forms() -> None:
    c = Circle((1.0, 2.0, 3.0), 0.5, start_angle=0.25, turns=0.75)
    assert c.length == pytest.approx(2 * math.pi * 0.5 * 0.75, rel=1e-15)
    for s in np.linspace(0, 1, 17):
        ph = 0.25 + 2 * math.pi * 0.75 * s
        r, F = c.frame_at(s)
        assert np.allclose(r, [1 + 0.5 * math.cos(ph), 2 + 0.5 * math.sin(ph), 3], atol=1e-15)
        assert np.allclose(F[:, 0], [-math.sin(ph), math.cos(ph), 0], atol=1e-15)
        assert np.allclose(F[:, 1], [-math.cos(ph), -math.sin(ph), 0], atol=1e-15)
        assert np.allclose(F[:, 2], [0, 0, 1], atol=1e-15)
        assert c.curvature(s) == pytest.approx(2.0, rel=1e-14)
    tilted = Circle((0, 0, 0), 1.0, normal=(0, 0, -2))
    assert np.allclose(tilted.frame_at(0.3)[1][:, 2], [0, 0, -1], atol=1e-15)


def test_line_frame() -> None:
    line = paper_line()
    F = line.frames(np.linspace(0, 1, 101))
    t = np.array([-0.34, 0.15, 0.0]) / math.hypot(0.34, 0.15)
    assert np.allclose(F[:, :, 0], t, atol=1e-15)
    assert np.allclose(F[:, :, 1], [0, 0, -1], atol=1e-15)  # world -z ⟂ t
    assert np.abs(np.einsum("ij,ij->i", F[:, :, 0], F[:, :, 1])).max() < 1e-15
    assert line.curvature(0.5) == 0.0
    vertical = Line((0, 0, 0), (0, 0, -1))
    assert np.allclose(vertical.frame_at(0.5)[1][:, 1], [1, 0, 0])


# ------------------------------------------------------------------ polyline
def test_polyline_geometry() -> None:
    p = Polyline([[0, 0, 0], [1, 0, 0], [1, 1, 0]], 0.2)
    # exact length: two straight parts 0.8 each plus a quarter circle r = 0.2
    assert p.length == pytest.approx(1.6 + 0.5 * math.pi * 0.2, rel=1e-14)
    assert p.corner_radii.tolist() == [pytest.approx(0.2)]
    s_mid = (0.8 + 0.25 * math.pi * 0.2) / p.length
    assert p.curvature(s_mid) == pytest.approx(5.0)
    assert p.curvature(0.1) == 0.0
    centre = np.array([0.8, 0.2, 0.0])
    assert np.linalg.norm(p.position(s_mid) - centre) == pytest.approx(0.2, abs=1e-14)
    # shrink: requested radius too large for the short segments
    q = Polyline([[0, 0, 0], [0.1, 0, 0], [0.1, 0.1, 0], [0.2, 0.1, 0]], 1.0)
    assert np.all(q.corner_radii < 1.0)
    assert np.allclose(q.corner_radii, 0.05)


def test_polyline_c1_and_exact_length() -> None:
    p = Polyline(POLY_PTS, 0.08)
    s = np.linspace(0, 1, 400001)
    x = p.positions(s)
    chord = np.linalg.norm(np.diff(x, axis=0), axis=1).sum()
    assert chord == pytest.approx(p.length, rel=1e-9)
    t = p.frames(s)[:, :, 0]
    assert angles(t[1:], t[:-1]).max() < 1e-3
    assert np.allclose(x[0], POLY_PTS[0]) and np.allclose(x[-1], POLY_PTS[-1])


def test_polyline_errors() -> None:
    with pytest.raises(PathError, match="blend_radius"):
        Polyline(POLY_PTS, 0.0)
    with pytest.raises(PathError, match=r"points\[1\]"):
        Polyline([[0, 0, 0], [0, 0, 0], [1, 0, 0]], 0.1)
    with pytest.raises(PathError, match=r"points\[1\]"):
        Polyline([[0, 0, 0], [1, 0, 0], [0, 0, 0]], 0.1)
    with pytest.raises(PathError, match="points"):
        Polyline([[0, 0, 0]], 0.1)


# ------------------------------------------------------------------ spline
def test_spline_interpolates_waypoints() -> None:
    sp = Spline(SPLINE_PTS)
    W = np.array(SPLINE_PTS)
    assert np.abs(sp.positions(sp.knot_s) - W).max() < 1e-12
    assert sp.distance_to(W).max() < 1e-9


def test_spline_arc_length_parameterisation() -> None:
    sp = Spline(SPLINE_PTS)
    s = np.linspace(0, 1, 1001)
    _, r1, _ = sp._derivatives(s)
    assert np.abs(np.linalg.norm(r1, axis=1) / sp.length - 1).max() < 1e-6
    h = 1e-6
    s_in = np.random.default_rng(9).uniform(h, 1 - h, 300)
    fd = (sp.positions(s_in + h) - sp.positions(s_in - h)) / (2 * h)
    assert np.abs(np.linalg.norm(fd, axis=1) / sp.length - 1).max() < 1e-6

    # dense polyline estimate (chord sum) + Richardson extrapolation
    def chord(n: int) -> float:
        x = sp.positions(np.linspace(0, 1, n + 1))
        return float(np.linalg.norm(np.diff(x, axis=0), axis=1).sum())

    c1, c2 = chord(100000), chord(200000)
    assert abs((c2 + (c2 - c1) / 3) / sp.length - 1) < 1e-7
    assert abs(c2 / sp.length - 1) < 1e-7


def test_spline_is_c2() -> None:
    sp = Spline(SPLINE_PTS)
    h = 1e-4

    def d2(s: float) -> np.ndarray:
        return (sp.position(s + h) - 2 * sp.position(s) + sp.position(s - h)) / h**2

    scale = max(np.linalg.norm(d2(s)) for s in np.linspace(0.01, 0.99, 99))
    for sk in sp.knot_s[1:-1]:
        left, right = d2(sk - 2 * h), d2(sk + 2 * h)
        assert np.linalg.norm(left - right) < 0.02 * scale
        # analytic second derivative (w.r.t. s) agrees with finite differences
        _, _, r2 = sp._derivatives(np.array([sk - 1e-9, sk + 1e-9]))
        assert np.linalg.norm(r2[0] - r2[1]) < 1e-5 * scale
        assert np.linalg.norm(r2[0] - d2(sk)) < 1e-3 * scale
    # natural end conditions: zero curvature at both ends
    assert sp.curvature(0.0) < 1e-12 and sp.curvature(1.0) < 1e-12


def test_spline_two_points_is_straight() -> None:
    sp = Spline([[0, 0, 0], [1, 2, 2]])
    assert sp.length == pytest.approx(3.0, rel=1e-14)
    assert np.allclose(sp.position(0.5), [0.5, 1, 1])
    assert np.allclose(sp.frame_at(0.5)[1][:, 1], Line((0, 0, 0), (1, 2, 2)).frame_at(0.5)[1][:, 1])


# ------------------------------------------------------------------ validation
@pytest.mark.parametrize(
    ("factory", "field"),
    [
        (lambda: Line((0, 0, 0), (0, 0, 0)), "end"),
        (lambda: Line((0, 0, float("nan")), (0, 0, 1)), "start"),
        (lambda: Line((0, 0), (0, 0, 1)), "start"),
        (lambda: Circle((0, 0, 0), 0.0), "radius"),
        (lambda: Circle((0, 0, 0), 1.0, normal=(0, 0, 0)), "normal"),
        (lambda: Circle((0, 0, 0), 1.0, turns=-1), "turns"),
        (lambda: Helix((0, 0, 0), -0.1, 2, 0.05), "radius"),
        (lambda: Helix((0, 0, 0), 0.1, 0, 0.05), "turns"),
        (lambda: Helix((0, 0, 0), 0.1, 2, float("inf")), "rise_per_turn"),
        (lambda: Helix((0, 0, 0), 0.1, 2, 0.05, axis=(0, 0, 0)), "axis"),
        (lambda: Helix((0, 0, 0), True, 2, 0.05), "radius"),
        (lambda: Spline([[0, 0, 0]]), "waypoints"),
        (lambda: Spline([[0, 0, 0]] * 10001), "waypoints"),
        (lambda: Spline([[0, 0, 0], [1, 0, 0], [1, 0, 0]]), "waypoints[2]"),
    ],
)
def test_constructor_validation(factory, field: str) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(PathError) as info:
        factory()
    assert info.value.field == field
    assert str(info.value).startswith(field)


def test_distance_many_pieces_blocked_search() -> None:
    """Long paths use the blocked coarse search; compare with brute force."""
    rng = np.random.default_rng(10)
    wp = np.cumsum(rng.normal(size=(90, 3)) * 0.05, axis=0)
    for path in (Polyline(wp, 0.02), Spline(wp)):
        assert path._coarse_s().size > 300  # exercises the blocked branch
        pts = rng.uniform(wp.min(0) - 0.05, wp.max(0) + 0.05, (100, 3))
        pts[:50] = path.positions(rng.uniform(0, 1, 50)) + rng.normal(size=(50, 3)) * 1e-3
        brute = _brute_distance(path, pts, 200001)
        got = path.distance_to(pts)
        assert np.all(got <= brute + 1e-9)
        assert np.all(brute - got < 1e-5)
        on = path.positions(rng.uniform(0, 1, 200))
        assert path.distance_to(on).max() < 1e-7


# ------------------------------------------------------------------ compiled scalar kernels
# The scalar Spline / Polyline evaluation as it was in Python before the compiled kernels
# (paths/spline.py, paths/polyline.py and RMFTable.normal in paths/frames.py), copied
# verbatim; only the list copies of the tables that the old constructors kept are built
# here from the paths' numpy tables (the same values, read with .tolist()).
_REF_GL8_X, _REF_GL8_W = np.polynomial.legendre.leggauss(8)
_REF_GL8 = list(zip(((_REF_GL8_X + 1.0) / 2.0).tolist(), (_REF_GL8_W / 2.0).tolist(), strict=True))
_REF_NEWTON_TOL = 1e-6
_REF_MAX_INV_ITERS = 60


def _ref_clamp_s(s: float) -> float:
    if s != s:
        raise ValueError("s must not be NaN")
    return 0.0 if s < 0.0 else (1.0 if s > 1.0 else float(s))


def _ref_scalar_frame(px, py, pz, t, n):  # type: ignore[no-untyped-def]
    tx, ty, tz = t
    nx, ny, nz = n
    return np.array((px, py, pz)), np.array(
        (
            (tx, nx, ty * nz - tz * ny),
            (ty, ny, tz * nx - tx * nz),
            (tz, nz, tx * ny - ty * nx),
        )
    )


class _RefRMF:
    def __init__(self, path: Spline | Polyline) -> None:
        self._s_list = path._rmf.nodes.tolist()
        self._n_list = path._rmf.node_normals.tolist()
        self._m = len(self._s_list)

    def normal(self, s: float, tx: float, ty: float, tz: float) -> tuple[float, float, float]:
        sl = self._s_list
        j = bisect_right(sl, s) - 1
        if j < 0:
            j = 0
        elif j > self._m - 2:
            j = self._m - 2
        s0 = sl[j]
        w = (s - s0) / (sl[j + 1] - s0)
        a = self._n_list[j]
        b = self._n_list[j + 1]
        nx = a[0] + w * (b[0] - a[0])
        ny = a[1] + w * (b[1] - a[1])
        nz = a[2] + w * (b[2] - a[2])
        d = nx * tx + ny * ty + nz * tz
        nx, ny, nz = nx - d * tx, ny - d * ty, nz - d * tz
        nr = math.sqrt(nx * nx + ny * ny + nz * nz)
        return nx / nr, ny / nr, nz / nr


class _RefSpline:
    def __init__(self, sp: Spline) -> None:
        self._L = sp.length
        self._coef_list = [tuple(tuple(c) for c in span) for span in sp._coef.tolist()]
        self._q_list = [tuple(r) for r in sp._q.tolist()]
        self._sigma_list = sp._sigma.tolist()
        self._s_list = sp._s_nodes.tolist()
        self._t_list = sp._t_loc.tolist()
        self._du_list = sp._dudS.tolist()
        self._span_list = sp._span.tolist()
        self._t_end_list = sp._t_end.tolist()
        self._rmf = _RefRMF(sp)

    def _locate(self, s: float) -> tuple[int, float]:
        sl = self._s_list
        j = bisect_right(sl, s) - 1
        if j < 0:
            j = 0
        elif j >= len(sl) - 1:
            j = len(sl) - 2
        k = self._span_list[j]
        s0 = sl[j]
        ds = sl[j + 1] - s0
        w = (s - s0) / ds
        lo = t0 = self._t_list[j]
        hi = t1 = self._t_end_list[j]
        m0, m1 = self._du_list[j] * ds, self._du_list[j + 1] * ds
        w2, w3 = w * w, w * w * w
        t = (
            (2 * w3 - 3 * w2 + 1) * t0
            + (w3 - 2 * w2 + w) * m0
            + (-2 * w3 + 3 * w2) * t1
            + (w3 - w2) * m1
        )
        if not lo <= t <= hi:
            t = lo + w * (hi - lo)
        q0, q1, q2, q3, q4 = self._q_list[k]
        target = s * self._L - self._sigma_list[j]
        tol = _REF_NEWTON_TOL * (t1 - t0)
        for _ in range(_REF_MAX_INV_ITERS):
            span_t = t - t0
            acc = 0.0
            for x, wt in _REF_GL8:
                u = t0 + x * span_t
                acc += wt * math.sqrt(max(q0 + u * (q1 + u * (q2 + u * (q3 + u * q4))), 0.0))
            err = acc * span_t - target
            if err > 0.0:
                hi = t
            else:
                lo = t
            g = math.sqrt(max(q0 + t * (q1 + t * (q2 + t * (q3 + t * q4))), 0.0))
            tn = t - err / g if g > 0.0 else 0.5 * (lo + hi)
            if not lo <= tn <= hi:
                tn = 0.5 * (lo + hi)
            if abs(tn - t) <= tol:
                return k, tn
            t = tn
        return k, t

    def _eval(self, s: float) -> tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]]:
        k, t = self._locate(s)
        a, b, c, d = self._coef_list[k]
        r = tuple(a[i] + t * (b[i] + t * (c[i] + t * d[i])) for i in range(3))
        ru = tuple(b[i] + t * (2.0 * c[i] + 3.0 * t * d[i]) for i in range(3))
        ruu = tuple(2.0 * c[i] + 6.0 * t * d[i] for i in range(3))
        return r, ru, ruu

    def position(self, s: float) -> np.ndarray:
        return np.array(self._eval(_ref_clamp_s(s))[0])

    def tangent(self, s: float) -> np.ndarray:
        ru = self._eval(_ref_clamp_s(s))[1]
        g = math.sqrt(ru[0] ** 2 + ru[1] ** 2 + ru[2] ** 2)
        return np.array((ru[0] / g, ru[1] / g, ru[2] / g))

    def curvature(self, s: float) -> float:
        _, (x, y, z), (p, q, r) = self._eval(_ref_clamp_s(s))
        cx, cy, cz = y * r - z * q, z * p - x * r, x * q - y * p
        g = math.sqrt(x * x + y * y + z * z)
        return math.sqrt(cx * cx + cy * cy + cz * cz) / (g * g * g)

    def frame_at(self, s: float) -> tuple[np.ndarray, np.ndarray]:
        s = _ref_clamp_s(s)
        r, ru, _ = self._eval(s)
        g = math.sqrt(ru[0] ** 2 + ru[1] ** 2 + ru[2] ** 2)
        t = (ru[0] / g, ru[1] / g, ru[2] / g)
        n = self._rmf.normal(s, t[0], t[1], t[2])
        return _ref_scalar_frame(r[0], r[1], r[2], t, n)


class _RefPolyline:
    def __init__(self, p: Polyline) -> None:
        self._L = p.length
        self._start_list = p._start.tolist()
        self._pieces = [
            (tuple(o), tuple(u), tuple(w), float(r))
            for o, u, w, r in zip(
                p._origin.tolist(), p._U.tolist(), p._W.tolist(), p._rad, strict=True
            )
        ]
        self._rmf = _RefRMF(p)

    def _eval(
        self, s: float
    ) -> tuple[tuple[float, float, float], tuple[float, float, float], float]:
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

    def position(self, s: float) -> np.ndarray:
        return np.array(self._eval(_ref_clamp_s(s))[0])

    def tangent(self, s: float) -> np.ndarray:
        return np.array(self._eval(_ref_clamp_s(s))[1])

    def curvature(self, s: float) -> float:
        return self._eval(_ref_clamp_s(s))[2]

    def frame_at(self, s: float) -> tuple[np.ndarray, np.ndarray]:
        s = _ref_clamp_s(s)
        p, t, _ = self._eval(s)
        n = self._rmf.normal(s, t[0], t[1], t[2])
        return _ref_scalar_frame(p[0], p[1], p[2], t, n)


_KERNEL_PTS = [(0.3, 0.4, 0.15), (0.2, 0.5, 0.2), (0.1, 0.55, 0.15), (0.0, 0.6, 0.2)]
_WALK = np.cumsum(np.random.default_rng(10).normal(size=(90, 3)) * 0.05, axis=0)
KERNEL_PATHS = {
    "spline": lambda: Spline(_KERNEL_PTS),
    "spline-s-bend": lambda: Spline(SPLINE_PTS),
    "spline-walk": lambda: Spline(_WALK),  # many spans, refined node table
    "spline-2pt": lambda: Spline([[0, 0, 0], [1, 2, 2]]),
    "polyline": lambda: Polyline(_KERNEL_PTS, blend_radius=0.02),
    "polyline-shrunk": lambda: Polyline(POLY_PTS, 0.08),
    "polyline-walk": lambda: Polyline(_WALK, 0.02),
    "polyline-starts-on-arc": lambda: Polyline([[0, 0, 0], [1, 0, 0], [1, 1, 0]], 2.0),
    "polyline-1-piece": lambda: Polyline([[0, 0, 0], [0.2, 0.1, -0.3]], 0.05),
}


def _kernel_test_s(path: Spline | Polyline) -> np.ndarray:
    """Random s (fixed seed), the ends, every RMF / arc-length node and, for a spline, every
    waypoint, for a polyline every piece boundary (line/arc joints, both ends of each blend
    arc), each also one ulp and 1e-9 to either side; all clamped to [0, 1]."""
    special = [np.array([0.0, 1.0]), path._rmf.nodes]
    if isinstance(path, Spline):
        special += [path.knot_s, path._s_nodes]
    else:
        special.append(path._start / path.length)
    sp = np.concatenate(special)
    s = np.concatenate(
        (
            np.random.default_rng(11).uniform(0.0, 1.0, 3000),
            sp,
            np.nextafter(sp, -1.0),
            np.nextafter(sp, 2.0),
            sp - 1e-9,
            sp + 1e-9,
        )
    )
    return np.clip(s, 0.0, 1.0)


@pytest.mark.parametrize("make", KERNEL_PATHS.values(), ids=KERNEL_PATHS.keys())
def test_compiled_scalar_matches_python_reference(make) -> None:  # type: ignore[no-untyped-def]
    """frame_at (the compiled kernel, also behind frame_into), position, tangent and
    curvature of Spline / Polyline equal the pre-kernel scalar Python code to 1e-14 at
    random s, s = 0 and 1, waypoints / corners, both sides of every blend arc and node."""
    path = make()
    ref = _RefSpline(path) if isinstance(path, Spline) else _RefPolyline(path)
    s_all = _kernel_test_s(path)
    got_r, got_R, exp_r, exp_R = [], [], [], []
    for s in s_all.tolist():
        r, R = path.frame_at(s)
        er, eR = ref.frame_at(s)
        got_r.append(r)
        got_R.append(R)
        exp_r.append(er)
        exp_R.append(eR)
    np.testing.assert_allclose(np.array(got_r), np.array(exp_r), rtol=0.0, atol=1e-14)
    np.testing.assert_allclose(np.array(got_R), np.array(exp_R), rtol=0.0, atol=1e-14)
    for s in s_all[::7].tolist():
        np.testing.assert_allclose(path.position(s), ref.position(s), rtol=0.0, atol=1e-14)
        np.testing.assert_allclose(path.tangent(s), ref.tangent(s), rtol=0.0, atol=1e-14)
        assert path.curvature(s) == pytest.approx(ref.curvature(s), rel=1e-14, abs=1e-14)
    # outside [0, 1] clamps like the reference; the kernels' tables are read-only
    for s in (-0.25, 1.5):
        np.testing.assert_allclose(path.frame_at(s)[1], ref.frame_at(s)[1], rtol=0.0, atol=1e-14)
    assert not path._kf.flags.writeable and not path._ki.flags.writeable
