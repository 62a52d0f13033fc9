"""The paper's experiments, full length, with the default realism (slow: ~2 min).

Bounds are what the simulation achieves, times a margin (MARGIN = 1.5), not the real
robot's Table 2/3 values, which are 5-40x looser. Each bound names the value it was set
from; re-measure them all with ``python -m app.results`` (the README's table; summary.json
has every digit) after a change that moves them (e.g. new link masses), and update
MEASURED. The summaries are checked against independent computations: path distance by
dense sampling (the helix) or the closed form (the line), RMSE in plain numpy from the
written CSV, forward kinematics on a fresh MjData.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from app.recorder import INDEX
from app.runner import make_config, run_scenario
from app.scenario import load_scenario
from tests.fk import fk_mismatch_m

pytestmark = pytest.mark.slow

MARGIN = 1.5
# Measured on this branch (default realism, seed 0) with `python -m app.results` [mm, mrad]:
MEASURED = {
    "helix-fm": {"rmse_path_mm": 0.0163},
    "helix-fam": {"rmse_path_mm": 0.0269},
    "helix-cvf": {"rmse_path_mm": 0.0204},
    "fm_fam_diff_mm": 0.0106,
    "fm_cvf_diff_mm": 0.0041,
    "linear": {
        "rmse_cart_mm": (0.0384, 0.0282, 0.0087),
        "rmse_joint_mrad": (0.040, 0.293, 0.865, 0.222, 0.429, 0.112),
        "s_advance_in_free_windows": 0.143,  # each of the four gaps, on the virtual force
    },
}
LINE_A = np.array([0.34, 0.45, 0.15])  # paper eq. (19) [m]
LINE_B = np.array([0.0, 0.6, 0.15])


@pytest.fixture(scope="module")
def helix_runs():
    out = {}
    for name in ("helix-fm", "helix-fam", "helix-cvf"):
        sc = load_scenario(name)
        out[name] = run_scenario(sc, make_config(sc))
    return out


@pytest.fixture(scope="module")
def linear_run():
    sc = load_scenario("linear")
    return run_scenario(sc, make_config(sc))


def _csv_rows(run, tmp_path) -> tuple[np.ndarray, list[str]]:
    """The run's trajectory.csv as written, read back with plain numpy."""
    file = tmp_path / "trajectory.csv"
    run.sim.recorder.write_csv(file)
    header = file.read_text().splitlines()[0].split(",")
    return np.loadtxt(file, delimiter=",", skiprows=1), header


def _polyline_distance(points: np.ndarray, vertices: np.ndarray) -> np.ndarray:
    """Distance of each point to the polyline through ``vertices`` (brute force over the
    vertices, then the two segments beside the nearest one)."""
    out = np.empty(len(points))
    for a in range(0, len(points), 256):
        p = points[a : a + 256]
        d2 = ((p[:, None, :] - vertices[None, :, :]) ** 2).sum(axis=2)
        k = np.argmin(d2, axis=1)
        best = np.full(len(p), np.inf)
        for lo in (k - 1, k):
            best = np.minimum(best, _to_segments(p, vertices, lo))
        out[a : a + 256] = best
    return out


def _to_segments(p: np.ndarray, vertices: np.ndarray, lo: np.ndarray) -> np.ndarray:
    """Distance of each point ``p[i]`` to the segment ``vertices[lo[i]] → vertices[lo[i]+1]``."""
    lo = np.clip(lo, 0, len(vertices) - 2)
    v0, v1 = vertices[lo], vertices[lo + 1]
    seg = v1 - v0
    u = np.clip(((p - v0) * seg).sum(axis=1) / (seg * seg).sum(axis=1), 0.0, 1.0)
    return np.linalg.norm(p - (v0 + u[:, None] * seg), axis=1)


def _polyline_distance_coarse_to_fine(
    points: np.ndarray, vertices: np.ndarray, stride: int = 40
) -> np.ndarray:
    """The same distance, found in two passes: the nearest of every ``stride``-th vertex by
    brute force, then every segment within one coarse spacing either side of it. Exact as
    long as each point is much nearer the path than the path is to itself elsewhere (a
    helix turn is centimetres from the next; the tool stays within a millimetre); the
    test checks it against the one-pass brute force on a subset."""
    coarse = vertices[::stride]
    out = np.empty(len(points))
    for a in range(0, len(points), 1024):
        p = points[a : a + 1024]
        k = np.argmin(((p[:, None, :] - coarse[None, :, :]) ** 2).sum(axis=2), axis=1) * stride
        best = np.full(len(p), np.inf)
        for j in range(-stride, stride + 1):
            best = np.minimum(best, _to_segments(p, vertices, k + j))
        out[a : a + 1024] = best
    return out


def _segment_distance(points: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    ab = b - a
    u = np.clip(((points - a) @ ab) / (ab @ ab), 0.0, 1.0)
    return np.linalg.norm(points - (a + u[:, None] * ab), axis=1)


def _rms_mm(x: np.ndarray) -> float:
    return float(np.sqrt(np.mean(x**2)) * 1e3)


@pytest.mark.parametrize("name", ["helix-fm", "helix-fam", "helix-cvf"])
def test_helix_summary_against_independent_numbers(name, helix_runs, tmp_path):
    run = helix_runs[name]
    data, header = _csv_rows(run, tmp_path)
    col = {h: i for i, h in enumerate(header)}
    xyz = data[:, [col["x"], col["y"], col["z"]]]
    # the helix sampled densely (40 001 points, 31 µm apart: polyline error < 1e-9 m)
    vertices = run.scenario.path.positions(np.linspace(0.0, 1.0, 40_001))
    dist = _polyline_distance_coarse_to_fine(xyz, vertices)
    subset = slice(None, None, 97)  # the fast search agrees with brute force, point by point
    np.testing.assert_allclose(dist[subset], _polyline_distance(xyz[subset], vertices), atol=1e-12)
    rmse = _rms_mm(dist)
    assert run.summary["rmse_path_mm"] == pytest.approx(rmse, rel=1e-4, abs=1e-6)
    cart = xyz - data[:, [col["xd"], col["yd"], col["zd"]]]
    ours = np.sqrt(np.mean(cart**2, axis=0)) * 1e3
    np.testing.assert_allclose(run.summary["rmse_cart_mm"], ours, rtol=1e-4, atol=1e-6)
    assert fk_mismatch_m(run.rows) <= 1e-9  # one instant per row, on the full run


def test_helix_rmse_and_differences(helix_runs):
    rmse = {k: r.summary["rmse_path_mm"] for k, r in helix_runs.items()}
    for name, value in rmse.items():
        assert value <= MARGIN * MEASURED[name]["rmse_path_mm"], (name, value)
        assert helix_runs[name].summary["final_s"] == 1.0, name
    fam = abs(rmse["helix-fm"] - rmse["helix-fam"])
    cvf = abs(rmse["helix-fm"] - rmse["helix-cvf"])
    assert fam <= MARGIN * MEASURED["fm_fam_diff_mm"], fam
    assert cvf <= MARGIN * MEASURED["fm_cvf_diff_mm"], cvf


def test_helix_fam_holds_still_when_nobody_pushes(helix_runs):
    rows = helix_runs["helix-fam"].rows
    t, s = rows[:, INDEX["t"]], rows[:, INDEX["s"]]
    pause = (t > 8.1) & (t < 8.9)  # between the first and second push
    assert np.ptp(s[pause]) < 1e-4


def test_linear_summary_against_independent_numbers(linear_run, tmp_path):
    data, header = _csv_rows(linear_run, tmp_path)
    col = {h: i for i, h in enumerate(header)}
    xyz = data[:, [col["x"], col["y"], col["z"]]]
    rmse = _rms_mm(_segment_distance(xyz, LINE_A, LINE_B))  # closed form, paper's A and B
    assert linear_run.summary["rmse_path_mm"] == pytest.approx(rmse, rel=1e-4, abs=1e-6)
    q = data[:, [col[f"q{i}"] for i in range(1, 7)]]
    qd = data[:, [col[f"qd{i}"] for i in range(1, 7)]]
    joint = np.sqrt(np.mean((q - qd) ** 2, axis=0)) * 1e3
    np.testing.assert_allclose(linear_run.summary["rmse_joint_mrad"], joint, rtol=1e-4)
    assert linear_run.summary["max_speed_mps"] == pytest.approx(
        np.abs(data[:, col["v"]]).max(), rel=1e-6
    )
    assert fk_mismatch_m(linear_run.rows) <= 1e-9


def test_linear_test_numbers(linear_run):
    s = linear_run.summary
    m = MEASURED["linear"]
    for axis, (ours, ref) in enumerate(zip(s["rmse_cart_mm"], m["rmse_cart_mm"], strict=True)):
        assert ours <= MARGIN * ref, ("xyz"[axis], ours, ref)
    for j, (ours, ref) in enumerate(zip(s["rmse_joint_mrad"], m["rmse_joint_mrad"], strict=True)):
        assert ours <= MARGIN * ref, (j + 1, ours, ref)
    region2 = s["regions"][1]
    assert region2["s_min"] == 0.0  # pushed back to the start
    assert s["final_s"] == 1.0


def test_linear_region4_is_three_stairs(linear_run):
    """Figure 6d: s holds during each z push and advances on the virtual force between
    them (and still has some way to go when region 4 ends, as in the paper's region 5)."""
    s = linear_run.summary
    assert len(s["s_change_in_z_pushes"]) == 3
    assert max(s["s_change_in_z_pushes"]) < 0.002, s["s_change_in_z_pushes"]
    advance = s["s_advance_in_free_windows"]
    assert len(advance) == 4
    assert min(advance) >= MEASURED["linear"]["s_advance_in_free_windows"] / MARGIN, advance
    region4, region5 = s["regions"][3], s["regions"][4]
    assert region4["s_max"] < 1.0 and region5["s_max"] == 1.0


def test_linear_pushes_are_the_papers_only(linear_run):
    """Nobody touches the tool outside the pushes of section 3.2: no force in regions 1 and 5,
    in the pause of region 2 (29-31 s) or between the z pushes; and in region 4 the force
    is along z (tremor aside)."""
    rows = linear_run.rows
    t = rows[:, INDEX["t"]]
    h = rows[:, INDEX["hx"] : INDEX["hz"] + 1]
    quiet = (t <= 16.0) | (t >= 78.0) | ((t >= 29.0) & (t <= 31.0))
    for t0, t1 in linear_run.scenario.spec.checks["free_windows"]:
        quiet |= (t >= t0) & (t <= t1)
    assert not h[quiet].any()
    in_z = np.zeros(len(t), dtype=bool)
    for t0, t1 in linear_run.scenario.spec.checks["z_push_windows"]:
        in_z |= (t >= t0) & (t <= t1)
    assert np.all(np.abs(h[in_z, 2]) > 10 * np.linalg.norm(h[in_z, :2], axis=1))
    region4 = (t > 59.0) & (t < 78.0)
    assert np.all(np.linalg.norm(h[region4 & ~in_z, :2], axis=1) < 2.0)  # tremor and ramps


@pytest.mark.parametrize("name", ["linear", "helix-fm", "helix-fam", "helix-cvf"])
def test_no_commanded_speed_above_top_speed(name, helix_runs, linear_run):
    run = linear_run if name == "linear" else helix_runs[name]
    top = run.config.params.admittance.top_speed
    assert run.summary["max_speed_mps"] <= top + 1e-12


@pytest.mark.parametrize("at", [(0.0, 0.0, -0.1), (0.0, 0.0, 0.1)])
def test_helix_fam_with_pushes_off_the_tcp(at, helix_runs):
    """Every push 0.1 m from the TCP along the tool axis (−0.1: up the tool, on its body;
    +0.1: the issue's [0, 0, 0.1], beyond the tip): the full-wrench compensation keeps the
    path as accurate as with pushes at the TCP (issue 10: RMSE ≤ 0.05 mm, |FM − FAM| ≤
    0.021 mm). Measured: 0.0253 / 0.0310 mm RMSE, 1.11× the TCP-push run at most."""
    sc = load_scenario("helix-fam")
    sc.pushes = [dataclasses.replace(p, at=at) for p in sc.pushes]
    run = run_scenario(sc, make_config(sc))
    rmse = run.summary["rmse_path_mm"]
    fm = helix_runs["helix-fm"].summary["rmse_path_mm"]
    tcp = helix_runs["helix-fam"].summary["rmse_path_mm"]
    assert run.summary["final_s"] == 1.0
    assert rmse <= 0.05
    assert abs(rmse - fm) <= 0.021
    assert rmse <= MARGIN * tcp, (rmse, tcp)
