"""The three PNG figures of one run, drawn from plain arrays (numpy and matplotlib only).

:class:`RunFigures` builds the empty figures (axes, labels, titles) first and draws the data
when it arrives, in two stages: the path and the time series from the trajectory columns,
then the error figure from the path error (eq. 23), which is computed later. The stages let
``guidesim run`` prepare the figures in child processes while the simulation runs, each
drawing some of them (:mod:`app.output_children`); :func:`app.plots.plot_run` draws all three,
in-process.

Figures are made with :class:`matplotlib.figure.Figure` directly, not pyplot: no GUI backend
is loaded and nothing is kept in pyplot's figure registry (faster, and thread-safe). This
module imports neither MuJoCo nor numba nor :mod:`paths`, so a plotting process starts fast,
and matplotlib only when a figure is made, so the simulating process can use
:func:`plot_columns` without loading it.
"""

from __future__ import annotations

from pathlib import Path as FsPath
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from matplotlib.figure import Figure

FIGURE_FILES = ("path3d.png", "timeseries.png", "error.png")
FIGURE_STEMS = tuple(name.removesuffix(".png") for name in FIGURE_FILES)
REF_SAMPLES = 400  # points of the reference curve r_p(s) drawn in path3d.png


#: the columns each figure shows
FIGURE_COLUMNS: dict[str, tuple[str, ...]] = {
    "path3d": ("x", "y", "z"),
    "timeseries": ("t", "s", "ft", "fn", "fb", "fx", "fy", "fz", "v", "c"),
    "error": ("t", "x", "y", "z", "xd", "yd", "zd"),
}


def _shown(figures: tuple[str, ...]) -> tuple[str, ...]:
    """The trajectory columns the named figures show, in the trajectory's column order."""
    from app.columns import COLUMNS

    return tuple(c for c in COLUMNS if any(c in FIGURE_COLUMNS[f] for f in figures))


#: trajectory columns (app.columns.COLUMNS names) the figures show
PLOT_COLUMNS: tuple[str, ...] = _shown(FIGURE_STEMS)


def plot_columns(rows: np.ndarray, figures: tuple[str, ...] | None = None) -> dict[str, np.ndarray]:
    """The :data:`PLOT_COLUMNS` of trajectory rows (N, len(COLUMNS)), (N,) each; only those
    the named ``figures`` show if given."""
    from app.columns import INDEX

    names = PLOT_COLUMNS if figures is None else _shown(figures)
    return {name: np.ascontiguousarray(rows[:, INDEX[name]]) for name in names}


class RunFigures:
    """The figures of one run titled ``title``: those named in ``figures`` (stems of
    :data:`FIGURE_FILES`, all by default); axes and labels are made on construction."""

    def __init__(self, title: str, figures: tuple[str, ...] = FIGURE_STEMS) -> None:
        from matplotlib.figure import Figure

        unknown = set(figures) - set(FIGURE_STEMS)
        if unknown:
            raise ValueError(f"unknown figures {sorted(unknown)}; known: {FIGURE_STEMS}")
        self.title = title
        self.figures = figures
        if "path3d" in figures:
            self._path_fig = Figure(figsize=(6.4, 5.2))
            ax = self._path_fig.add_subplot(projection="3d")
            ax.set_xlabel("x [m]")
            ax.set_ylabel("y [m]")
            ax.set_zlabel("z [m]")
            ax.set_title(f"{title}: path")
            self._path_ax = ax
        if "timeseries" in figures:
            self._series_fig = Figure(figsize=(8, 11))
            axes = self._series_fig.subplots(5, 1, sharex=True)
            labels = ("s [-]", "force TNB [N]", "force base [N]", "v [mm/s]", "c [N s/m]")
            for a, label in zip(axes, labels, strict=True):
                a.set_ylabel(label)
            axes[4].set_xlabel("t [s]")
            axes[0].set_title(f"{title}: path parameter, forces, speed, damping")
            self._series_axes = axes
        if "error" in figures:
            self._error_fig = Figure(figsize=(8, 6))
            axes = self._error_fig.subplots(2, 1, sharex=True)
            axes[0].set_ylabel("path error [mm]")
            axes[1].set_ylabel("r − r_d [mm]")
            axes[1].set_xlabel("t [s]")
            self._error_axes = axes

    def draw_path_and_series(
        self, cols: dict[str, np.ndarray], ref: np.ndarray, out_dir: FsPath
    ) -> list[FsPath]:
        """Write ``path3d.png`` and ``timeseries.png`` (those of :attr:`figures`).
        ``cols``: the :data:`PLOT_COLUMNS` of the trajectory (N,) each; ``ref``: (M, 3)
        reference points r_p(s) [m]."""
        out = []
        if "path3d" in self.figures:
            ax = self._path_ax
            ax.plot(*ref.T, "k--", lw=1, label="reference r_p(s)")
            ax.plot(cols["x"], cols["y"], cols["z"], "r-", lw=0.8, label="actual r")
            ax.scatter(*ref[0], c="g", s=25, label="start")
            ax.scatter(*ref[-1], c="b", s=25, label="goal")
            ax.legend(loc="upper left", fontsize=8)
            out.append(_save(self._path_fig, out_dir / FIGURE_FILES[0]))
        if "timeseries" in self.figures:
            t = cols["t"]
            axes = self._series_axes
            axes[0].plot(t, cols["s"])
            for name, style in zip(("ft", "fn", "fb"), ("-", "--", ":"), strict=True):
                axes[1].plot(t, cols[name], style, label=name)
            axes[1].legend(fontsize=8, ncol=3)
            for name in ("fx", "fy", "fz"):
                axes[2].plot(t, cols[name], label=name)
            axes[2].legend(fontsize=8, ncol=3)
            axes[3].plot(t, cols["v"] * 1e3)
            axes[4].plot(t, cols["c"])
            out.append(_save(self._series_fig, out_dir / FIGURE_FILES[1]))
        return out

    def draw_error(
        self, cols: dict[str, np.ndarray], path_error_m: np.ndarray, out_dir: FsPath
    ) -> FsPath:
        """Write ``error.png``: eq. (23) per row (``path_error_m`` (N,) [m]) and r − r_d."""
        t = cols["t"]
        axes = self._error_axes
        d = path_error_m * 1e3
        rmse = float(np.sqrt(np.mean(d**2)))
        axes[0].plot(t, d, lw=0.8, label="distance to path (eq. 23)")
        axes[0].axhline(rmse, color="g", ls="--", label=f"RMSE {rmse:.4f} mm")
        axes[0].legend(fontsize=8)
        for name in "xyz":
            err = (cols[name] - cols[f"{name}d"]) * 1e3
            axes[1].plot(t, err, lw=0.8, label=f"{name} − {name}d")
        axes[1].legend(fontsize=8, ncol=3)
        return _save(self._error_fig, out_dir / FIGURE_FILES[2])


def _save(fig: Figure, file: FsPath) -> FsPath:
    # A legend lies inside its axes, so it cannot move the layout: leaving it out of
    # tight_layout skips a search for the "best" place among the 30 000-point lines (the
    # draw still makes it; the PNG is the same, pixel for pixel).
    legends = [leg for ax in fig.axes if (leg := ax.get_legend()) is not None]
    for leg in legends:
        leg.set_in_layout(False)
    fig.tight_layout()
    for leg in legends:
        leg.set_in_layout(True)
    # zlib level 1: a few percent larger files, several times faster to encode
    fig.savefig(file, dpi=110, pil_kwargs={"compress_level": 1})
    return file
