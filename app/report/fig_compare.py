"""Figures of the comparisons: inner-loop torques and spectra, admittance laws, robustness."""

from __future__ import annotations

from pathlib import Path as FsPath

import matplotlib.pyplot as plt
import numpy as np

from app.metrics import TAU
from app.recorder import INDEX
from app.report.figcommon import envelope, save, stride
from app.report.measures import HF_CUTOFF_HZ

TORQUES_IN = (14.0, 12.0)
SPECTRA_IN = (10.0, 5.0)
ADMITTANCE_IN = (11.0, 10.0)
ROBUST_IN = (12.0, 4.8)
JOINTS_SHOWN = (0, 1, 2)  # joints 1-3 carry most of the torque


def inner_torques(
    runs: dict[str, np.ndarray], zoom: tuple[float, float], file: FsPath, title: str
) -> FsPath:
    """Per controller (rows) joint 1-3 torques over the run (left) and in a zoom (right)."""
    fig, axes = plt.subplots(
        len(runs), 2, figsize=TORQUES_IN, squeeze=False, gridspec_kw={"width_ratios": (2, 1)}
    )
    for r, (name, rows) in enumerate(runs.items()):
        t = rows[:, INDEX["t"]]
        tau = rows[:, TAU]
        m = (t >= zoom[0]) & (t <= zoom[1])
        for j in JOINTS_SHOWN:
            tb, lo, hi = envelope(t, tau[:, j])
            axes[r, 0].fill_between(tb, lo, hi, color=f"C{j}", lw=0.6, label=f"$\\tau_{j + 1}$")
            axes[r, 1].plot(t[m], tau[m, j] - tau[m, j].mean(), lw=0.8)
        axes[r, 0].axvspan(*zoom, color="#ddd", zorder=0)
        axes[r, 0].set_ylabel(f"{name}\n[N m]")
        axes[r, 0].set_xlim(t[0], t[-1])
        axes[r, 1].set_xlim(*zoom)
        axes[r, 0].legend(fontsize=7, ncol=3, loc="upper right")
        for ax in axes[r]:
            ax.grid(alpha=0.3)
    axes[0, 0].set_title("joint torques, whole run (grey: zoom window)", fontsize=10)
    axes[0, 1].set_title(f"zoom {zoom[0]:.2f}-{zoom[1]:.2f} s, minus window mean", fontsize=10)
    axes[-1, 0].set_xlabel("t [s]")
    axes[-1, 1].set_xlabel("t [s]")
    fig.suptitle(f"{title}: inner-loop torques on the same helix CVF run", fontsize=12)
    return save(fig, file)


def torque_spectra(runs: dict[str, np.ndarray], dt: float, file: FsPath, title: str) -> FsPath:
    """One-sided amplitude spectrum of the joint-1 and joint-2 torques per controller."""
    fig, axes = plt.subplots(1, 2, figsize=SPECTRA_IN, squeeze=False)
    for j in (0, 1):
        ax = axes[0, j]
        for name, rows in runs.items():
            x = rows[:, TAU][:, j]
            spec = np.abs(np.fft.rfft(x - x.mean())) * 2 / len(x)
            freq = np.fft.rfftfreq(len(x), dt)
            keep = np.unique(np.geomspace(1, len(freq) - 1, 3000).astype(int))
            ax.loglog(freq[keep], spec[keep] + 1e-12, lw=0.6, label=name)
        ax.axvline(HF_CUTOFF_HZ, color="k", ls="--", lw=1, label=f"{HF_CUTOFF_HZ:g} Hz")
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel(f"|τ{j + 1}| amplitude [N m]")
        ax.set_ylim(1e-7, None)
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=7)
    fig.suptitle(f"{title}: torque spectra (power above the dashed line = chattering)", fontsize=11)
    return save(fig, file)


def admittance_runs(
    runs: dict[str, np.ndarray], zoom: tuple[float, float], file: FsPath, title: str
) -> FsPath:
    """s(t), commanded speed v(t), damping c(t) per admittance law, and v in a zoom."""
    fig, axes = plt.subplots(4, 1, figsize=ADMITTANCE_IN)
    for name, full in runs.items():
        rows = full[stride(len(full))]  # thinned for drawing
        t = rows[:, INDEX["t"]]
        axes[0].plot(t, rows[:, INDEX["s"]], lw=1, label=name)
        axes[1].plot(t, rows[:, INDEX["v"]] * 1e3, lw=0.8, label=name)
        axes[2].plot(t, rows[:, INDEX["c"]], lw=0.8, label=name)
        rows = full
        t = rows[:, INDEX["t"]]
        m = (t >= zoom[0]) & (t <= zoom[1])
        axes[3].plot(t[m], rows[m, INDEX["v"]] * 1e3, lw=1, label=name)
    h = next(iter(runs.values()))
    th = np.linalg.norm(h[:, INDEX["hx"] : INDEX["hz"] + 1], axis=1)
    ax2 = axes[1].twinx()
    ax2.plot(h[:, INDEX["t"]], th, color="0.6", lw=0.5)
    ax2.set_ylabel("|human force| [N] (grey)")
    labels = ("s [-]", "v [mm/s]", "c [N s/m]", "v [mm/s] (zoom)")
    for ax, lab in zip(axes, labels, strict=True):
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="lower right")
    axes[3].set_xlabel("t [s]")
    axes[3].set_title(f"zoom {zoom[0]:.2f}-{zoom[1]:.2f} s: onset of the strong push", fontsize=10)
    fig.suptitle(f"{title}: admittance laws on the same scripted pushes", fontsize=12)
    return save(fig, file)


def robustness(
    sweeps: dict[str, dict[str, list[tuple[float, float | None, bool]]]],
    file: FsPath,
    title: str,
) -> FsPath:
    """Path RMSE vs each swept setting; ``sweeps[setting][inner]`` = [(level, rmse, ok)].

    Runs that failed (diverged, goal not reached, RMSE > 1 mm) are marked with a red ×.
    """
    fig, axes = plt.subplots(1, len(sweeps), figsize=ROBUST_IN, squeeze=False)
    for ax, (setting, curves) in zip(axes[0], sweeps.items(), strict=True):
        for k, (inner, pts) in enumerate(curves.items()):
            xs = [x for x, y, _ in pts if y is not None]
            ys = [y for _, y, _ in pts if y is not None]
            ax.semilogy(xs, ys, "o-", color=f"C{k}", label=inner)
            bad = [(x, y) for x, y, ok in pts if not ok and y is not None]
            if bad:
                ax.plot(*zip(*bad, strict=True), "x", color="red", ms=10, mew=2)
        ax.axhline(1.0, color="k", ls=":", lw=1, label="1 mm")
        ax.plot([], [], "x", color="red", label="fails a criterion")
        ax.set_xlabel(setting)
        ax.set_ylabel("path RMSE [mm]")
        ax.grid(alpha=0.3, which="both")
        ax.legend(fontsize=8)
    fig.suptitle(f"{title}: robustness on helix CVF", fontsize=12)
    return save(fig, file)
