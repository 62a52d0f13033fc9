"""Adaptive damping with a *fixed virtual mass*: the variant the authors compared against.

The paper's law (eqs. 17-18, :class:`controllers.AdaptiveAdmittance`) changes the damping c
with the push and scales the mass with it, m = c·(m/c), so the time constant m/c stays
0.0167 s. The variant here keeps the mass constant instead,

    m v̇ + c(f) v = f,   m = MASS_TAU_S · c_max   (the paper's mass at rest, 20 kg),

so the time constant m/c grows from 0.0167 s (light push, c = c_max) to 4× that (strong
push, c = c_min): a strong push is followed more sluggishly. Same DC gain 1/c, same force
saturation at f̄ and same end-stop behaviour as the paper's law.

``guidesim run`` has no switch for it; the report passes :class:`FixedMassSimulation` to
:func:`app.runner.run_scenario` (its outer loop's admittance object is replaced right after
construction, before the first tick), so the rest of the run — and its ``summary`` — is
exactly what ``run_scenario`` does for every other run.
"""

from __future__ import annotations

import math

from app.simulation import Simulation
from controllers import AdaptiveAdmittance, AdmittanceParams


class FixedMassAdmittance(AdaptiveAdmittance):
    """Eq. (18) damping with a constant virtual mass ``mass_kg`` [kg]."""

    def __init__(self, params: AdmittanceParams | None = None, mass_kg: float | None = None):
        super().__init__(params)
        p = self.params
        self.mass_kg = float(mass_kg) if mass_kg is not None else p.tau * p.c_max

    def time_constant(self) -> float:
        """Current m/c [s]."""
        return self.mass_kg / self.c

    def step(self, f: float, dt: float, gain: float = 1.0) -> float:
        """Advance with tangential force f [N]; return the new speed v [m/s]."""
        p = self.params
        f_sat = max(-p.f_bar, min(p.f_bar, f))
        self.c = self.damping(f_sat)
        v_target = gain * f_sat / self.c
        alpha = 1.0 - math.exp(-dt / self.time_constant())
        self.v += alpha * (v_target - self.v)
        return self.v


class FixedMassSimulation(Simulation):
    """A :class:`Simulation` whose outer loop uses :class:`FixedMassAdmittance`."""

    def start(self, path, s0: float = 0.0) -> None:  # type: ignore[no-untyped-def]
        super().start(path, s0)
        outer = self.controller.outer
        outer.admittance = FixedMassAdmittance(outer.admittance.params)
