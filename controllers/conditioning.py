"""F/T signal conditioning: what turns the raw sensor reading into f_ext (Figure 2).

The sensor sits between the flange and the tool, so besides the human's push it feels the
tool's weight and inertia and its own bias. Per tick:

1. bias: the mean reading over the first ``tare_s`` seconds, tool at rest and untouched,
   minus the tool's expected load there (the tare a real cell does at start-up);
2. tool load: f_tool = m_tool (a_tool − g), with a_tool the controller's own estimate of the
   tool acceleration (its commanded acceleration), removed in the base frame;
3. rotation to the base frame with R_base_ft from the encoders' forward kinematics;
4. a 2nd-order Butterworth low-pass.

Sign convention (MuJoCo's site force sensor on the tool body, checked in
``tests/test_model.py``): the reading is the force exerted on the tool by the sensor, in the
sensor frame. Newton on the tool: m a = R_base_ft · reading + m g + f_ext, so
f_ext = m (a − g) − R_base_ft · reading.
"""

from __future__ import annotations

import math

import numpy as np

from controllers.kernels import biquad_step, condition_force
from controllers.params import ConditioningParams

GRAVITY = np.array([0.0, 0.0, -9.81])  # [m/s^2], base frame


class Biquad:
    """2nd-order Butterworth low-pass, direct form II transposed, on (n,) channels."""

    def __init__(self, cutoff_hz: float, dt: float, n: int = 3) -> None:
        k = math.tan(math.pi * cutoff_hz * dt)
        q = 1.0 / math.sqrt(2.0)
        norm = 1.0 / (1.0 + k / q + k * k)
        self.b0 = k * k * norm
        self.b1 = 2.0 * self.b0
        self.b2 = self.b0
        self.a1 = 2.0 * (k * k - 1.0) * norm
        self.a2 = (1.0 - k / q + k * k) * norm
        self.z1 = np.zeros(n)
        self.z2 = np.zeros(n)
        self.b = np.array([self.b0, self.b1, self.b2])
        self.a = np.array([self.a1, self.a2])

    def reset(self, value: np.ndarray | None = None) -> None:
        """Set the state so that a constant input ``value`` gives a constant output."""
        self.z1[:] = 0.0
        self.z2[:] = 0.0
        if value is not None:
            x = np.asarray(value, dtype=float)
            # steady state: y = x, z1 = x (b1 - a1) + z2_ss, z2 = x (b2 - a2)
            self.z2[:] = x * (self.b2 - self.a2)
            self.z1[:] = x * (self.b1 - self.a1) + self.z2

    def __call__(self, x: np.ndarray) -> np.ndarray:
        y = np.empty_like(self.z1)
        biquad_step(
            np.asarray(x, dtype=float),
            self.b0,
            self.b1,
            self.b2,
            self.a1,
            self.a2,
            self.z1,
            self.z2,
            y,
        )
        return y


class ForceConditioner:
    """Raw F/T force (sensor frame) → conditioned external force f_ext (base frame)."""

    def __init__(
        self,
        tool_mass: float,
        dt: float,
        params: ConditioningParams | None = None,
    ) -> None:
        """Args:
        tool_mass: nominal mass of everything mounted after the sensor [kg].
        dt: sample period [s].
        """
        self.params = params or ConditioningParams()
        self.tool_mass = float(tool_mass)
        self.dt = float(dt)
        self.filter = Biquad(self.params.cutoff_hz, dt)
        self.bias = np.zeros(3)  # sensor frame [N]
        self._tare_sum = np.zeros(3)
        self._tare_n = 0
        self._tare_needed = max(1, round(self.params.tare_s / dt))
        self.f_ext = np.zeros(3)  # base frame [N]

    @property
    def tared(self) -> bool:
        """True once the bias is estimated."""
        return self._tare_n >= self._tare_needed

    def set_params(self, params: ConditioningParams) -> None:
        if params.cutoff_hz != self.params.cutoff_hz:
            old = self.f_ext.copy()
            self.filter = Biquad(params.cutoff_hz, self.dt)
            self.filter.reset(old)
        self.params = params

    def retare(self) -> None:
        """Start a new bias estimate (tool must be at rest and untouched)."""
        self._tare_sum[:] = 0.0
        self._tare_n = 0
        self.filter.reset()
        self.f_ext = np.zeros(3)

    def step(self, reading: np.ndarray, R_base_ft: np.ndarray, a_tool: np.ndarray) -> np.ndarray:
        """Condition one sample.

        Args:
            reading: (3,) raw force in the sensor frame [N].
            R_base_ft: (3, 3) sensor orientation in the base frame (from the encoders).
            a_tool: (3,) estimated tool acceleration, base frame [m/s^2].
        Returns:
            f_ext (3,) in the base frame [N]; zero while taring.
        """
        if not self.tared:
            # untouched: reading = R^T m (a − g) + bias  →  bias = reading − R^T load
            load_base = self.tool_mass * (a_tool - GRAVITY)  # m (a − g), base frame
            self._tare_sum += reading - R_base_ft.T @ load_base
            self._tare_n += 1
            if self.tared:
                self.bias = self._tare_sum / self._tare_n
            return self.f_ext
        flt = self.filter
        out = np.empty(3)
        condition_force(
            reading, self.bias, R_base_ft, self.tool_mass, a_tool, flt.b, flt.a, flt.z1, flt.z2, out
        )
        self.f_ext = out
        return out
