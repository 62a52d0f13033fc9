"""Joint rate estimation from quantised encoder angles.

A backward difference of quantised angles is noisy (one count per period is 2π/N/dt rad/s);
a first-order low-pass at ``cutoff_hz`` smooths it at the cost of a lag of 1/(2π f_c) s.
"""

from __future__ import annotations

import math

import numpy as np

from controllers.kernels import velocity_step


class VelocityEstimator:
    """q [rad] each tick → q̇ estimate [rad/s], (6,)."""

    def __init__(self, dt: float, cutoff_hz: float = 250.0, n: int = 6) -> None:
        if not (dt > 0 and cutoff_hz > 0 and math.isfinite(dt) and math.isfinite(cutoff_hz)):
            raise ValueError(
                f"velocity estimator: dt and cutoff must be > 0 (got {dt}, {cutoff_hz})"
            )
        self.dt = dt
        self.alpha = 1.0 - math.exp(-2.0 * math.pi * cutoff_hz * dt)
        self.q_prev: np.ndarray | None = None
        self.dq = np.zeros(n)

    def reset(self, q: np.ndarray) -> None:
        self.q_prev = np.array(q, dtype=float)
        self.dq = np.zeros_like(self.q_prev)

    def step(self, q: np.ndarray) -> np.ndarray:
        if self.q_prev is None:
            self.reset(q)
            return self.dq
        velocity_step(q, self.q_prev, self.dq, self.alpha, self.dt)
        return self.dq
