"""Mode select (14), end stops, and the path parameter of the outer loop."""

from __future__ import annotations

import numpy as np
import pytest

from controllers import AdmittanceParams, Mode, OuterLoop
from paths import paper_helix, paper_line

DT = 1e-3


def _steps(loop: OuterLoop, force_fn, seconds: float) -> list[float]:
    s = []
    for _ in range(round(seconds / DT)):
        loop.step(force_fn(loop), DT)
        s.append(loop.s)
    return s


def test_perpendicular_push_gives_zero_projection_and_stops():
    loop = OuterLoop(paper_helix(), AdmittanceParams(f_v=40.0), s0=0.3)
    _steps(loop, lambda lp: np.zeros(3), 1.0)  # moving at the virtual-force speed
    assert loop.v == pytest.approx(40 / 750, rel=1e-6)
    s0 = loop.s
    # 50 N along n, then along b: ‖f‖ ≥ f_th, f·t = 0 → f_proj = 0 (14)
    for col in (1, 2):
        loop.admittance.v = 40 / 750
        _steps(loop, lambda lp, c=col: 50.0 * lp.R_tnb[:, c], 0.5)
        assert loop.mode == Mode.HUMAN
        assert loop.f_t == pytest.approx(0.0, abs=1e-9)
        assert abs(loop.v) < 1e-9
    # it moved only while v decayed with time constant m/c: at most v τ each time
    assert loop.s - s0 < 2 * (40 / 750) * 0.0167 / paper_helix().length + 1e-4 + (
        40 / 750 / paper_helix().length
    )


def test_tangential_push_moves_along_its_sign():
    loop = OuterLoop(paper_line(), AdmittanceParams(f_v=0.0), s0=0.5)
    s = _steps(loop, lambda lp: 30.0 * lp.R_tnb[:, 0], 1.0)
    assert s[-1] > 0.5 and loop.mode == Mode.HUMAN
    c = loop.admittance.damping(30.0)
    assert loop.v == pytest.approx(30.0 / c, rel=1e-6)
    s = _steps(loop, lambda lp: -30.0 * lp.R_tnb[:, 0], 2.0)
    assert s[-1] < 0.5


def test_below_threshold_uses_virtual_force():
    loop = OuterLoop(paper_line(), AdmittanceParams(f_v=40.0, f_th=1.2))
    _steps(loop, lambda lp: np.array([0.0, 0.0, 1.0]), 0.2)  # 1 N < f_th
    assert loop.mode == Mode.VIRTUAL
    assert loop.f_t == 40.0


def test_free_motion_reaches_goal_and_stays_in_range():
    loop = OuterLoop(paper_line(), AdmittanceParams(f_v=40.0))
    s = np.array(_steps(loop, lambda lp: np.zeros(3), 10.0))
    assert s.max() == 1.0 and s.min() >= 0.0
    assert loop.mode == Mode.GOAL and loop.v == 0.0
    # a forward push at the goal does nothing; a backward push is followed
    _steps(loop, lambda lp: 50.0 * lp.R_tnb[:, 0], 0.5)
    assert loop.s == 1.0
    _steps(loop, lambda lp: -50.0 * lp.R_tnb[:, 0], 0.5)
    assert loop.s < 1.0


def test_start_stop_when_pushed_backward():
    loop = OuterLoop(paper_line(), AdmittanceParams(f_v=40.0), s0=0.05)
    s = np.array(_steps(loop, lambda lp: -80.0 * lp.R_tnb[:, 0], 3.0))
    assert s.min() == 0.0
    assert loop.mode == Mode.START
    assert abs(loop.v) < 1e-12


@pytest.mark.parametrize("f", [100.0, 1000.0, -1000.0])
def test_speed_limit_whatever_the_push(f):
    p = AdmittanceParams()
    loop = OuterLoop(paper_helix(), p, s0=0.5)
    v = []
    for _ in range(1000):
        loop.step(f * loop.R_tnb[:, 0], DT)
        v.append(loop.v)
    assert np.max(np.abs(v)) <= p.top_speed + 1e-12


def test_reference_point_is_on_the_path_and_velocity_tangent():
    path = paper_helix()
    loop = OuterLoop(path, AdmittanceParams(f_v=40.0))
    _steps(loop, lambda lp: np.zeros(3), 2.0)
    r, R = path.frame_at(loop.s)
    np.testing.assert_allclose(loop.r_d, r, atol=1e-12)
    np.testing.assert_allclose(loop.dr_d, loop.v * R[:, 0], atol=1e-12)
