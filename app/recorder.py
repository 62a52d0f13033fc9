"""Per-tick trajectory log: a preallocated array, written to ``trajectory.csv``.

One row is one instant, the start of a tick at time ``t``: the plant's state then (joint
angles q and the TCP position of exactly those angles, both simulator truth); the reference
for that instant (s, r_d = r_p(s), q_d: what the controller computed for t in the tick
before; in each tick it advances them by one period, to the next instant, before the inner
loop uses them); the conditioned force (and its TNB components on the frame at s), speed,
damping, mode and torque that the controller computed in that tick from its readings of
that state; and the human's force applied during the tick. The F/T reading the controller
conditioned in that tick is MuJoCo's sensor value of the previous step (a sensor's inherent
one-sample delay); nothing else is shifted.
``tests/test_trajectory_instant.py`` checks that forward kinematics of each row's q gives
its x y z to 1e-9 m.
"""

from __future__ import annotations

from pathlib import Path as FsPath

import numpy as np
from numba import njit

# the columns and the CSV format live in app.columns (no numba: plotting processes use it)
from app.columns import COLUMNS, INDEX, csv_text, read_csv

__all__ = ["COLUMNS", "INDEX", "Recorder", "csv_text", "fill_row", "read_csv"]


@njit(cache=True)
def fill_row(
    row, t, s, tcp, r_d, q, q_d, f, R_tnb, v, c, mode, tau, push, gain
):  # pragma: no cover
    """Write one tick into ``row`` in the order of :data:`COLUMNS`."""
    row[0] = t
    row[1] = s
    for i in range(3):
        row[2 + i] = tcp[i]
        row[5 + i] = r_d[i]
        row[20 + i] = f[i]
        row[23 + i] = f[0] * R_tnb[0, i] + f[1] * R_tnb[1, i] + f[2] * R_tnb[2, i]
        row[35 + i] = push[i]
    for i in range(6):
        row[8 + i] = q[i]
        row[14 + i] = q_d[i]
        row[29 + i] = tau[i]
    row[26] = v
    row[27] = c
    row[28] = mode
    row[38] = gain


class Recorder:
    """Grows in blocks; ``rows`` is a (n, len(COLUMNS)) view of what was recorded."""

    BLOCK = 10_000

    def __init__(self, capacity: int = BLOCK) -> None:
        self.buf = np.zeros((max(capacity, 1), len(COLUMNS)))
        self.n = 0

    def next_row(self) -> np.ndarray:
        if self.n >= len(self.buf):
            self.buf = np.concatenate([self.buf, np.zeros((self.BLOCK, len(COLUMNS)))])
        row = self.buf[self.n]
        self.n += 1
        return row

    @property
    def rows(self) -> np.ndarray:
        return self.buf[: self.n]

    def column(self, name: str) -> np.ndarray:
        return self.rows[:, INDEX[name]]

    def write_csv(self, file: str | FsPath) -> None:
        FsPath(file).write_text(csv_text(self.rows))
