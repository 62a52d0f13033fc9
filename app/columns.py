"""The columns of a trajectory (one row per 1 ms tick) and its ``trajectory.csv`` text.

What a row holds, instant by instant, is described in :mod:`app.recorder`, which fills them.
This module imports numpy only, so processes that just format or plot rows (the output
children of ``guidesim run``, :mod:`app.output_children`) start fast.
"""

from __future__ import annotations

from pathlib import Path as FsPath

import numpy as np

COLUMNS: tuple[str, ...] = (
    "t",  # time [s]
    "s",  # path parameter [-]
    "x",
    "y",
    "z",  # actual TCP, base frame [m] (simulator truth, for evaluation)
    "xd",
    "yd",
    "zd",  # desired r_d [m]
    *(f"q{i}" for i in range(1, 7)),  # joint angles [rad] (truth)
    *(f"qd{i}" for i in range(1, 7)),  # desired joint angles q_d [rad]
    "fx",
    "fy",
    "fz",  # conditioned force f_ext, base frame [N]
    "ft",
    "fn",
    "fb",  # its TNB components [N]
    "v",  # commanded speed along the path [m/s]
    "c",  # virtual damping [N s/m]
    "mode",  # 0 virtual force, 1 human, 2 at goal, 3 at start, 4 yielding, 5 joint move
    *(f"tau{i}" for i in range(1, 7)),  # commanded joint torque [N m]
    "hx",
    "hy",
    "hz",  # force the (scripted or mouse) human applied, world [N] (truth)
    "gain",  # constraint-awareness factor on the admittance gain [-]
)
INDEX = {name: i for i, name in enumerate(COLUMNS)}

CSV_HEADER = ",".join(COLUMNS) + "\n"


def csv_text(rows: np.ndarray) -> str:
    """``trajectory.csv`` of rows (N, len(COLUMNS)): a header line, then one line per tick,
    9 significant digits (``%.9g``), ``mode`` as an integer. The same text as
    ``np.savetxt`` with these formats, made by one %-format over the whole table (about
    1.5x faster than savetxt's per-row loop)."""
    return CSV_HEADER + csv_lines(rows)


def csv_lines(rows: np.ndarray) -> str:
    """The lines of :func:`csv_text` without the header: the CSV of consecutive blocks of
    rows, one after the other, is the CSV of all of them."""
    fmt = ["%.9g"] * len(COLUMNS)
    fmt[INDEX["mode"]] = "%d"
    line = ",".join(fmt) + "\n"
    return (line * len(rows)) % tuple(rows.ravel().tolist())


def read_csv(file: str | FsPath) -> dict[str, np.ndarray]:
    """Columns of a ``trajectory.csv`` by name."""
    data = np.genfromtxt(file, delimiter=",", names=True)
    return {name: np.asarray(data[name]) for name in data.dtype.names or ()}
