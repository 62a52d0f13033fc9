"""Adaptive first-order admittance, eqs. (15), (17), (18).

    m v̇ + c v = f                          (15)  DC gain 1/c, time constant m/c
    f̂ = min(|f| / f̄, 1)                    (17)
    c = (c_min − c_max) f̂ + c_max          (18)  and m = c · (m/c), the ratio held fixed

**Decision** (method.md leaves it open): the filter runs on the scalar speed along the path
tangent, v = ṙ_d · t, so ṙ_d = v t(s) always lies on the path's tangent. The input force is
saturated at f̄, so the commanded speed never exceeds the top speed f̄ / c_min whatever the push.
"""

from __future__ import annotations

import math

from controllers.params import AdmittanceParams


class AdaptiveAdmittance:
    """Scalar adaptive admittance; ``step`` advances by one control period."""

    def __init__(self, params: AdmittanceParams | None = None) -> None:
        self.params = params or AdmittanceParams()
        self.v = 0.0  # commanded speed along the tangent [m/s]
        self.c = self.params.c_max  # current damping [N s/m]
        self._alpha_dt = 0.0  # (dt, tau) the lag coefficient below was computed for
        self._alpha_tau = 0.0
        self._alpha = 0.0

    def set_params(self, params: AdmittanceParams) -> None:
        """Change parameters; the speed state is kept, so the change is bumpless."""
        self.params = params

    def reset(self) -> None:
        self.v = 0.0
        self.c = self.params.c_max

    def damping(self, f: float) -> float:
        """c from eqs. (17)-(18) for a projected force magnitude |f| [N]."""
        p = self.params
        f_hat = min(abs(f) / p.f_bar, 1.0)
        return (p.c_min - p.c_max) * f_hat + p.c_max

    def step(self, f: float, dt: float, gain: float = 1.0) -> float:
        """Advance with tangential force f [N]; return the new speed v [m/s].

        ``gain`` in [0, 1] scales the DC gain (constraint awareness raises the damping by
        1/gain); the time constant is unchanged.
        """
        p = self.params
        f_bar = p.f_bar
        f_sat = f_bar if f > f_bar else (-f_bar if f < -f_bar else f)
        c = self.c = self.damping(f_sat)
        # exact discretisation of the first-order lag v̇ = (v_target − v) / tau
        if dt != self._alpha_dt or p.tau != self._alpha_tau:
            self._alpha_dt, self._alpha_tau = dt, p.tau
            self._alpha = 1.0 - math.exp(-dt / p.tau)
        self.v += self._alpha * (gain * f_sat / c - self.v)
        return self.v
