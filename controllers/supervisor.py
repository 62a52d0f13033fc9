"""What the controller is doing: tracking the path, yielding, or moving in joint space.

Beyond the paper, for a serious tool: a push the drives cannot resist (hundreds of newtons on
the wrist) throws the arm off the path whatever the control law. Then the controller

1. notices it (the TCP is more than ``disturb_error`` from r_d) and **yields**: the outer loop
   freezes s, and the joint reference follows the measured angles, so the arm floats under
   gravity compensation instead of fighting the hand;
2. once the force has stayed below f_th for ``release_s``, **moves** back in joint space, on a
   smooth rest-to-rest trajectory, to the last configuration at which it tracked well, and
   resumes tracking from the s it had there.

The same joint move brings the arm to a new path's start ("approaching").
"""

from __future__ import annotations

from enum import IntEnum

import numpy as np

from controllers.joint_move import JointMove
from controllers.params import RecoveryParams


class Phase(IntEnum):
    TRACKING = 0
    YIELDING = 1
    MOVING = 2


class Supervisor:
    """State machine over :class:`Phase`; pure (no simulator access)."""

    def __init__(self, q0: np.ndarray, s0: float, dt: float, params: RecoveryParams) -> None:
        self.params = params
        self.dt = dt
        self.phase = Phase.TRACKING
        self.q_good = np.array(q0, dtype=float)  # last q_d at which tracking was good [rad]
        self.s_good = float(s0)
        self.move: JointMove | None = None
        self.move_t = 0.0
        self.s_resume = float(s0)
        self.reason = ""  # "approaching" / "recovering" / "yielding"
        self._quiet = 0
        self._n = 0

    def set_params(self, params: RecoveryParams) -> None:
        self.params = params

    # -- tracking ------------------------------------------------------------------------
    def tracking_tick(self, err: float, q_d: np.ndarray, s: float) -> bool:
        """Called each tracking tick with |r_d − r| [m]; True if the arm was overpowered."""
        p = self.params
        if err > p.disturb_error:
            self.phase, self.reason, self._quiet = Phase.YIELDING, "yielding", 0
            return True
        self._n += 1
        if err < p.good_error and self._n % 10 == 0:
            self.q_good[:] = q_d
            self.s_good = s
        return False

    # -- yielding ------------------------------------------------------------------------
    def yielding_tick(self, f_norm: float, f_th: float, q: np.ndarray) -> bool:
        """Called each yielding tick with |f_ext| [N]; True when the recovery move starts."""
        self._quiet = self._quiet + 1 if f_norm < f_th else 0
        if self._quiet * self.dt < self.params.release_s:
            return False
        self.begin_move(q, self.q_good, self.s_good, "recovering")
        return True

    # -- joint moves ---------------------------------------------------------------------
    def begin_move(
        self, q_from: np.ndarray, q_goal: np.ndarray, s_resume: float, reason: str
    ) -> None:
        p = self.params
        self.move = JointMove(q_from, q_goal, p.move_speed, p.move_accel)
        self.move_t = 0.0
        self.s_resume = float(s_resume)
        self.phase, self.reason = Phase.MOVING, reason

    def moving_tick(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, bool]:
        """(q_d, q̇_d, q̈_d, finished) of the joint move at this tick."""
        assert self.move is not None
        self.move_t += self.dt
        q, dq, ddq = self.move.sample(self.move_t)
        done = self.move.done(self.move_t)
        if done:
            self.phase, self.reason, self.move = Phase.TRACKING, "", None
            self.q_good[:] = q
            self.s_good = self.s_resume
        return q, dq, ddq, done
