"""Admittance (15), (17), (18): DC gain 1/c, time constant m/c, adaptive damping, top speed."""

from __future__ import annotations

import math

import numpy as np
import pytest

from controllers import AdaptiveAdmittance, AdmittanceParams, ControllerConfigError

DT = 1e-3


def _run(adm: AdaptiveAdmittance, f: float, seconds: float) -> np.ndarray:
    return np.array([adm.step(f, DT) for _ in range(round(seconds / DT))])


@pytest.mark.parametrize("f", [5.0, 40.0, 80.0, -30.0])
def test_dc_gain_is_one_over_c(f):
    p = AdmittanceParams()
    adm = AdaptiveAdmittance(p)
    v = _run(adm, f, 0.5)
    c = (p.c_min - p.c_max) * min(abs(f) / p.f_bar, 1.0) + p.c_max  # (17)-(18)
    assert adm.c == pytest.approx(c)
    assert v[-1] == pytest.approx(f / c, rel=1e-9)


def test_time_constant_is_m_over_c():
    p = AdmittanceParams(tau=0.05)
    adm = AdaptiveAdmittance(p)
    v = _run(adm, 40.0, 1.0)
    v_inf = 40.0 / adm.c
    # first-order step response: v(τ) = (1 − e^-1) v∞
    i_tau = round(p.tau / DT) - 1
    assert v[i_tau] == pytest.approx((1 - math.exp(-1)) * v_inf, rel=1e-9)


def test_paper_values_give_the_stated_top_speed():
    p = AdmittanceParams()
    assert p.top_speed == pytest.approx(0.2667, abs=1e-4)  # 266 mm/s (section 3.1)
    # with f_v = 40 N: c = 750 N s/m, v = 53.3 mm/s
    adm = AdaptiveAdmittance(p)
    assert _run(adm, p.f_v, 0.5)[-1] == pytest.approx(40 / 750)


@pytest.mark.parametrize("f", [80.0, 200.0, 1000.0, -1000.0])
def test_speed_never_exceeds_top_speed(f):
    p = AdmittanceParams()
    v = _run(AdaptiveAdmittance(p), f, 0.5)
    assert np.max(np.abs(v)) <= p.top_speed + 1e-12
    assert abs(v[-1]) == pytest.approx(p.top_speed)


def test_gain_scales_dc_gain_only():
    adm = AdaptiveAdmittance()
    assert _run(adm, 40.0, 0.5)[-1] == pytest.approx(40 / 750)
    adm.reset()
    v = np.array([adm.step(40.0, DT, gain=0.25) for _ in range(500)])
    assert v[-1] == pytest.approx(0.25 * 40 / 750)


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"c_min": 1300.0}, "admittance.c_min"),
        ({"tau": 0.0}, "admittance.tau"),
        ({"tau": -0.01}, "admittance.tau"),
        ({"f_bar": float("inf")}, "admittance.f_bar"),
        ({"f_th": -1.0}, "admittance.f_th"),
        ({"c_min": 50.0}, "admittance.f_bar"),  # 80/50 = 1.6 m/s > ISO/TS 15066 650 mm/s
    ],
)
def test_invalid_parameters_are_refused(kwargs, field):
    with pytest.raises(ControllerConfigError, match=field):
        AdmittanceParams(**kwargs)
