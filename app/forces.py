"""The scripted human: pushes as time windows with smooth ramps and a little hand tremor.

A push has a direction in the base frame or in the path's TNB frame (at the robot's current
path parameter), a magnitude [N], raised-cosine ramps at both ends, and an optional tremor:
a smooth random force of the given rms on every axis (a sum of sinusoids between 0.5 and
6 Hz with phases from the seed, so runs are deterministic).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Push:
    start_s: float
    end_s: float
    direction: tuple[float, float, float]
    magnitude_n: float
    frame: str = "base"  # "base" or "tnb"
    ramp_s: float = 0.3
    tremor_n: float = 0.0

    def envelope(self, t: float) -> float:
        """0 outside the window, 1 on its plateau, raised-cosine ramps between."""
        if t <= self.start_s or t >= self.end_s:
            return 0.0
        ramp = min(self.ramp_s, 0.5 * (self.end_s - self.start_s))
        if ramp <= 0:
            return 1.0
        x = min(t - self.start_s, self.end_s - t) / ramp
        return 1.0 if x >= 1.0 else 0.5 - 0.5 * math.cos(math.pi * x)


class ForceSchedule:
    """Force of the scripted human at time t, world frame [N]."""

    N_TONES = 6

    def __init__(self, pushes: list[Push], seed: int = 0) -> None:
        self.pushes = sorted(pushes, key=lambda p: p.start_s)
        rng = np.random.default_rng(seed + 104729)
        self._dirs = []
        for p in self.pushes:
            d = np.asarray(p.direction, dtype=float)
            self._dirs.append(d / np.linalg.norm(d))
        self._freq = rng.uniform(0.5, 6.0, size=(len(self.pushes), 3, self.N_TONES))
        self._phase = rng.uniform(0, 2 * math.pi, size=(len(self.pushes), 3, self.N_TONES))
        self._zero = np.zeros(3)
        self._zero.flags.writeable = False
        self._first_start = min((p.start_s for p in self.pushes), default=0.0)
        self._last_end = max((p.end_s for p in self.pushes), default=0.0)

    @property
    def end_s(self) -> float:
        return max((p.end_s for p in self.pushes), default=0.0)

    def force(self, t: float, R_tnb: np.ndarray) -> np.ndarray:
        """Force (3,) [N] at time t [s]; R_tnb (3, 3) the TNB frame at the current s.

        The returned array must not be modified (with no push active it is a shared zero)."""
        if not self.pushes or t <= self._first_start or t >= self._last_end:
            return self._zero
        total = np.zeros(3)
        for k, p in enumerate(self.pushes):
            if t <= p.start_s or t >= p.end_s:
                continue
            env = p.envelope(t)
            d = self._dirs[k]
            if p.frame == "tnb":
                d = R_tnb @ d
            total += env * p.magnitude_n * d
            if p.tremor_n > 0:
                w = 2 * math.pi * self._freq[k] * t + self._phase[k]
                # unit-rms sum of N sinusoids: amplitude sqrt(2/N) each
                total += env * p.tremor_n * math.sqrt(2.0 / self.N_TONES) * np.sin(w).sum(axis=1)
        return total

    def active(self, t: float) -> bool:
        return any(p.start_s < t < p.end_s for p in self.pushes)
