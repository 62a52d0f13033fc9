"""A smooth point-to-point joint trajectory (quintic time scaling, rest to rest).

Used to bring the arm onto a path: to its start when a path is applied ("approaching") and
back onto it after a push the drives could not resist ("recovering").
"""

from __future__ import annotations

import math

import numpy as np

from controllers.errors import ControllerConfigError

# quintic s(τ) = 10τ³ − 15τ⁴ + 6τ⁵: peak ṡ = 15/8 at τ = 1/2, peak |s̈| = 10/√3 at τ = (3 ± √3)/6
PEAK_VEL = 15.0 / 8.0
PEAK_ACC = 10.0 / math.sqrt(3.0)


class JointMove:
    """q(t) from q_start to q_goal (6,) [rad] within joint speed/acceleration limits."""

    def __init__(
        self,
        q_start: np.ndarray,
        q_goal: np.ndarray,
        v_max: float = 0.5,
        a_max: float = 2.0,
        min_duration: float = 0.3,
    ) -> None:
        """Args:
        v_max: largest joint speed on the way [rad/s]; a_max: largest acceleration [rad/s^2].
        """
        if not (v_max > 0 and a_max > 0 and math.isfinite(v_max) and math.isfinite(a_max)):
            raise ControllerConfigError(
                f"joint move: v_max, a_max must be > 0 (got {v_max}, {a_max})"
            )
        self.q_start = np.array(q_start, dtype=float)
        self.q_goal = np.array(q_goal, dtype=float)
        self.delta = self.q_goal - self.q_start
        span = float(np.max(np.abs(self.delta)))
        self.duration = max(
            min_duration, PEAK_VEL * span / v_max, math.sqrt(PEAK_ACC * span / a_max)
        )

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(q [rad], q̇ [rad/s], q̈ [rad/s^2]) at time t [s] from the start."""
        T = self.duration
        x = min(max(t / T, 0.0), 1.0)
        s = x**3 * (10 - 15 * x + 6 * x * x)
        ds = 30 * x * x * (1 - x) ** 2 / T
        dds = 60 * x * (1 - x) * (1 - 2 * x) / (T * T)
        return self.q_start + s * self.delta, ds * self.delta, dds * self.delta

    def done(self, t: float) -> bool:
        return t >= self.duration
