"""The common interface of the joint-space (inner-loop) controllers."""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np


@dataclass
class JointTarget:
    """Desired joint trajectory sample: q_d [rad], q̇_d [rad/s], q̈_d [rad/s^2], each (6,)."""

    q: np.ndarray
    dq: np.ndarray
    ddq: np.ndarray


class InnerLoop(ABC):
    """Joint torque from measured state, desired trajectory and the nominal dynamics.

    Implementations are pure: no simulator access; state (integrators) lives in the object
    and advances by ``dt`` per call of :meth:`torque`.
    """

    name: str = "inner"

    @abstractmethod
    def reset(self, q: np.ndarray, dq: np.ndarray, target: JointTarget) -> None:
        """Initialise internal states for the measured state and first target."""

    @abstractmethod
    def torque(
        self,
        q: np.ndarray,
        dq: np.ndarray,
        target: JointTarget,
        M: np.ndarray,
        h: np.ndarray,
        f: np.ndarray,
        dt: float,
    ) -> np.ndarray:
        """Joint torque τ (6,) [N m].

        Args:
            q, dq: measured joint angles [rad] and rates [rad/s] (from the encoders).
            target: desired joint trajectory at this tick.
            M: (6, 6) nominal inertia M0(q); h: (6,) C0 q̇ + G0; f: (6,) F0(q̇).
            dt: control period [s].
        """
