"""Shared figure helpers: fixed pixel sizes, region shading, TNB components of ṙ_d."""

from __future__ import annotations

from pathlib import Path as FsPath
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.transforms import blended_transform_factory

from app.recorder import INDEX

DPI = 100  # figures are saved at figsize × DPI pixels exactly (no bbox cropping)
REGION_COLORS = ("#e8f1fb", "#fdf0e3")


def col(rows: np.ndarray, *names: str) -> np.ndarray:
    """Columns of the logged rows by name, (N, len(names))."""
    return rows[:, [INDEX[n] for n in names]]


def save(fig: plt.Figure, file: FsPath) -> FsPath:
    fig.tight_layout()
    fig.savefig(file, dpi=DPI)
    plt.close(fig)
    return file


def shade_regions(ax: plt.Axes, regions: list[list[float]] | None) -> None:
    """Shade the numbered regions [[t0, t1], ...] and print their number at the top."""
    if not regions:
        return
    trans = blended_transform_factory(ax.transData, ax.transAxes)
    for i, (t0, t1) in enumerate(regions):
        ax.axvspan(t0, t1, color=REGION_COLORS[i % 2], zorder=0, lw=0)
        ax.text(
            0.5 * (t0 + t1),
            0.97,
            str(i + 1),
            transform=trans,
            ha="center",
            va="top",
            fontsize=9,
            fontweight="bold",
            color="#444",
        )


def tnb_velocity(rows: np.ndarray) -> np.ndarray:
    """(N, 3) the desired velocity ṙ_d = v t in the TNB frame: (v, 0, 0) [m/s].

    The outer loop commands ṙ_d along the tangent by construction, so its normal and
    binormal components are zero; they are plotted to show it, as in the paper.
    """
    v = rows[:, INDEX["v"]]
    return np.column_stack([v, np.zeros_like(v), np.zeros_like(v)])


def plot_tnb_forces(ax: plt.Axes, rows: np.ndarray) -> None:
    t = rows[:, INDEX["t"]]
    for name, label in zip(("ft", "fn", "fb"), ("$F_t$", "$F_n$", "$F_b$"), strict=True):
        ax.plot(t, rows[:, INDEX[name]], lw=0.8, label=label)
    ax.set_ylabel("force TNB [N]")
    ax.legend(fontsize=7, ncol=3, loc="lower right")


def plot_tnb_velocity(ax: plt.Axes, rows: np.ndarray) -> None:
    t = rows[:, INDEX["t"]]
    vel = tnb_velocity(rows) * 1e3
    for i, label in enumerate(("$\\dot r_{d,t}$", "$\\dot r_{d,n}$", "$\\dot r_{d,b}$")):
        ax.plot(t, vel[:, i], lw=0.9, ls=("-", "--", ":")[i], label=label)
    ax.set_ylabel("desired velocity TNB [mm/s]")
    ax.legend(fontsize=7, ncol=3, loc="lower right")


def plot_s(ax: plt.Axes, rows: np.ndarray) -> None:
    ax.plot(rows[:, INDEX["t"]], rows[:, INDEX["s"]], lw=1.0, color="C0")
    ax.set_ylabel("s [-]")
    ax.set_ylim(-0.05, 1.1)


def equal_3d(ax: Any, points: np.ndarray, pad: float = 0.05) -> None:
    """Same scale on x, y, z: a cube around ``points`` (N, 3) [m], so that micrometre
    deviations are not blown up by autoscaling."""
    lo, hi = points.min(axis=0), points.max(axis=0)
    centre = 0.5 * (lo + hi)
    half = 0.5 * float(np.max(hi - lo)) * (1 + pad)
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)
    ax.set_box_aspect((1, 1, 1))


MAX_POINTS = 4000  # per plotted line: more cannot show at these widths, and slows saving


def stride(n: int, max_points: int = MAX_POINTS) -> slice:
    """A slice keeping at most about ``max_points`` of ``n`` samples (for smooth signals)."""
    return slice(None, None, max(1, n // max_points))


def envelope(
    t: np.ndarray, y: np.ndarray, bins: int = 1500
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(t, min, max) of y over about ``bins`` equal bins (the last one may be shorter):
    keeps chattering and error spikes visible when thinned."""
    n = len(y) // bins
    if n < 2:
        return t, y, y
    idx = np.arange(0, len(y), n)
    return t[idx], np.minimum.reduceat(y, idx), np.maximum.reduceat(y, idx)
