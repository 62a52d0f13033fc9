"""Geometry tests for the paths package (seeded, explicit tolerances)."""

from __future__ import annotations

import math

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


def test_distance_against_brute_force(path: Path) -> None:
    rng = np.random.default_rng(7)
    coarse = path.sample(200)
    pts = rng.uniform(coarse.min(0) - 0.1, coarse.max(0) + 0.1, (100, 3))
    dense = path.positions(np.linspace(0, 1, 100001))  # (M, 3)
    c = dense.mean(0)
    q, x = pts - c, dense - c
    d2 = (q * q).sum(1)[:, None] - 2 * q @ x.T + (x * x).sum(1)
    brute = np.sqrt(np.maximum(d2.min(1), 0.0))
    got = path.distance_to(pts)
    assert np.all(got <= brute + 1e-9)
    assert np.all(brute - got < 1e-5)  # dense grid spacing ~ L / 1e5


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
        dense = path.positions(np.linspace(0, 1, 200001))
        c = dense.mean(0)
        q, x = pts - c, dense - c
        d2 = (q * q).sum(1)[:, None] - 2 * q @ x.T + (x * x).sum(1)
        brute = np.sqrt(np.maximum(d2.min(1), 0.0))
        got = path.distance_to(pts)
        assert np.all(got <= brute + 1e-9)
        assert np.all(brute - got < 1e-5)
        on = path.positions(rng.uniform(0, 1, 200))
        assert path.distance_to(on).max() < 1e-7
