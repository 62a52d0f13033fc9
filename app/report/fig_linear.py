"""Figure 6 equivalent: the linear test with its five regions."""

from __future__ import annotations

from pathlib import Path as FsPath

import matplotlib.pyplot as plt
import numpy as np

from app.metrics import XYZ, XYZ_D
from app.recorder import INDEX
from app.report.figcommon import (
    col,
    equal_3d,
    plot_s,
    plot_tnb_forces,
    plot_tnb_velocity,
    save,
    shade_regions,
    stride,
)
from paths import Path

SIZE_IN = (13.0, 11.0)


def figure6(
    rows: np.ndarray, path: Path, regions: list[list[float]] | None, file: FsPath, title: str
) -> FsPath:
    """(a) 3D path, (b) x, y, z desired vs actual, (c) base-frame forces, (d) s,
    (e) desired TNB velocities, (f) TNB forces; regions shaded and numbered."""
    rows = rows[stride(len(rows))]  # thinned for drawing; the tables use every sample
    t = rows[:, INDEX["t"]]
    fig = plt.figure(figsize=SIZE_IN)
    ax = fig.add_subplot(3, 2, 1, projection="3d")
    ref = path.sample(200)
    ax.plot(*ref.T, "k--", lw=1.2, label="desired $r_p(s)$")
    ax.plot(*rows[:, XYZ].T, "r-", lw=0.8, label="actual $r$")
    ax.scatter(*ref[0], c="g", s=25, label="A (s = 0)")
    ax.scatter(*ref[-1], c="b", s=25, label="B (s = 1)")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_title("(a) desired and actual 3D path, base frame", fontsize=10)
    ax.legend(fontsize=7, loc="upper left")
    equal_3d(ax, ref)

    axes = [fig.add_subplot(3, 2, k) for k in range(2, 7)]
    ax_b, ax_c, ax_d, ax_e, ax_f = axes
    act, des = rows[:, XYZ], rows[:, XYZ_D]
    for i, name in enumerate("xyz"):
        ax_b.plot(t, des[:, i], "--", lw=1.2, color=f"C{i}", label=f"${name}_d$")
        ax_b.plot(t, act[:, i], "-", lw=0.7, color=f"C{i}", alpha=0.8, label=f"${name}$")
    ax_b.set_ylabel("position [m]")
    ax_b.legend(fontsize=7, ncol=6, loc="center right")
    ax_b.set_title("(b) desired and actual Cartesian positions", fontsize=10)
    f = col(rows, "fx", "fy", "fz")
    for i, name in enumerate("xyz"):
        ax_c.plot(t, f[:, i], lw=0.8, label=f"$F_{name}$")
    ax_c.set_ylabel("force base [N]")
    ax_c.legend(fontsize=7, ncol=3, loc="lower right")
    ax_c.set_title("(c) forces in the robot base frame (conditioned F/T)", fontsize=10)
    plot_s(ax_d, rows)
    ax_d.set_title("(d) path parameter s", fontsize=10)
    plot_tnb_velocity(ax_e, rows)
    ax_e.set_title("(e) desired velocity $\\dot r_d$ in the TNB frame", fontsize=10)
    plot_tnb_forces(ax_f, rows)
    ax_f.set_title("(f) forces in the TNB frame", fontsize=10)
    for a in axes:
        shade_regions(a, regions)
        a.set_xlim(t[0], t[-1])
        a.set_xlabel("t [s]")
        a.grid(alpha=0.3)
    fig.suptitle(f"{title}: linear test (paper Figure 6); regions 1-5 shaded", fontsize=12)
    return save(fig, file)
