"""Figures 7, 8 and 9 equivalents: the helix runs FM, FAM and CVF."""

from __future__ import annotations

import math
from pathlib import Path as FsPath

import matplotlib.pyplot as plt
import numpy as np
from mpl_toolkits.mplot3d.art3d import Line3DCollection

from app.metrics import XYZ
from app.recorder import INDEX
from app.report.figcommon import (
    envelope,
    equal_3d,
    plot_s,
    plot_tnb_forces,
    plot_tnb_velocity,
    save,
    stride,
)
from paths import Path

CONNECT_EVERY = 10  # error connectors every 10 samples, as in the paper's Figure 8
FIG7_IN = (15.0, 10.0)
FIG8_IN = (15.0, 10.0)
FIG9_IN = (11.0, 9.0)


def figure7(runs: dict[str, np.ndarray], file: FsPath, title: str) -> FsPath:
    """3 × 3: per case (rows FM, FAM, CVF) TNB forces, s(t) and desired TNB velocities."""
    fig, axes = plt.subplots(3, 3, figsize=FIG7_IN, squeeze=False)
    letters = "abcdefghi"
    for r, (case, full) in enumerate(runs.items()):
        rows = full[stride(len(full))]  # thinned for drawing
        t = rows[:, INDEX["t"]]
        plot_tnb_forces(axes[r, 0], rows)
        plot_s(axes[r, 1], rows)
        plot_tnb_velocity(axes[r, 2], rows)
        names = ("external forces", "parameter s", "desired velocities")
        for c in range(3):
            ax = axes[r, c]
            ax.set_title(f"({letters[3 * r + c]}) {names[c]} - {case}", fontsize=10)
            ax.set_xlim(t[0], t[-1])
            ax.set_xlabel("t [s]")
            ax.grid(alpha=0.3)
    fig.suptitle(f"{title}: helix FM, FAM, CVF in the TNB frame (paper Figure 7)", fontsize=12)
    return save(fig, file)


def magnification(error_m: float, target_m: float = 0.01) -> float:
    """A 1-2-5 factor that draws an error of ``error_m`` about ``target_m`` long [-]
    (figure 8 passes the 99th percentile of the connector lengths)."""
    if error_m <= 0:
        return 1.0
    raw = target_m / error_m
    exp = math.floor(math.log10(raw))
    for m in (5, 2, 1):
        if m * 10**exp <= raw:
            return float(m * 10**exp)
    return float(10**exp)


def closest_points(rows: np.ndarray, path: Path) -> tuple[np.ndarray, np.ndarray]:
    """(recorded points (N, 3), their closest reference points (N, 3)) [m]."""
    p = rows[:, XYZ]
    return p, path.positions(path.closest_s(p))


def figure8(
    runs: dict[str, np.ndarray], path: Path, file: FsPath, title: str
) -> tuple[FsPath, dict[str, float]]:
    """Reference vs recorded helix with error connectors every 10 samples: top row true
    scale (as the paper), bottom row connectors magnified by a stated factor.

    Returns the file and the magnification used per case.
    """
    fig = plt.figure(figsize=FIG8_IN)
    ref = path.sample(600)
    factors: dict[str, float] = {}
    for c, (case, rows) in enumerate(runs.items()):
        p, q = closest_points(rows[::CONNECT_EVERY], path)
        err = p - q
        mag = magnification(float(np.percentile(np.linalg.norm(err, axis=1), 99)))
        factors[case] = mag
        for r, scale in enumerate((1.0, mag)):
            ax = fig.add_subplot(2, 3, 1 + c + 3 * r, projection="3d")
            ax.plot(*ref.T, "k--", lw=1.0, label="$r_p(s)$ reference")
            tip = q + scale * err
            ax.plot(
                *(tip if r else p).T,
                "r-",
                lw=0.7,
                label="$r(s)$ recorded" + (f" (error × {scale:g})" if r else ""),
            )
            segs = np.stack([q, tip], axis=1)
            ax.add_collection3d(Line3DCollection(segs, colors="g", linewidths=0.5, alpha=0.7))
            ax.plot([], [], "g:", label="distance to $r_p$" + (f" × {scale:g}" if r else ""))
            ax.set_xlabel("x [m]", fontsize=8)
            ax.set_ylabel("y [m]", fontsize=8)
            ax.set_zlabel("z [m]", fontsize=8)
            ax.tick_params(labelsize=7)
            what = f"connectors × {scale:g}" if r else "true scale"
            ax.set_title(f"({'abc'[c]}) {case}: {what}", fontsize=10)
            ax.legend(fontsize=7, loc="upper left")
            equal_3d(ax, ref)
    fig.suptitle(
        f"{title}: helix tracking, error connectors every {CONNECT_EVERY} samples "
        "(paper Figure 8); bottom row magnified",
        fontsize=12,
    )
    return save(fig, file), factors


def figure9(
    runs: dict[str, np.ndarray], dists_mm: dict[str, np.ndarray], file: FsPath, title: str
) -> FsPath:
    """Per-sample distance to the reference (eq. 23) with its RMSE (eq. 24), per case."""
    fig, axes = plt.subplots(len(runs), 1, figsize=FIG9_IN, squeeze=False)
    for i, (case, rows) in enumerate(runs.items()):
        ax = axes[i, 0]
        t = rows[:, INDEX["t"]]
        d = dists_mm[case]
        rmse = float(np.sqrt(np.mean(d**2)))
        tb, lo, hi = envelope(t, d)
        ax.fill_between(tb, lo, hi, color="b", lw=0.6, label="distance to $r_p$ (eq. 23)")
        ax.axhline(rmse, color="g", ls="--", lw=1.2, label=f"RMSE {rmse:.4f} mm (eq. 24)")
        ax.set_ylabel("error [mm]")
        ax.set_xlim(t[0], t[-1])
        ax.set_title(f"({'abc'[i]}) {case}", fontsize=10)
        ax.legend(fontsize=8, loc="upper right")
        ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("t [s]")
    fig.suptitle(f"{title}: distance error and RMSE (paper Figure 9)", fontsize=12)
    return save(fig, file)
