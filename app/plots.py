"""PNG plots of one run (``guidesim run`` without ``--no-plots``), in this process.

The figures themselves are :class:`app.run_figures.RunFigures`; ``guidesim run`` draws them
in child processes instead (:mod:`app.output_children`), with the same code.
"""

from __future__ import annotations

from pathlib import Path as FsPath

import numpy as np

from app.metrics import path_distances
from app.run_figures import REF_SAMPLES, RunFigures, plot_columns
from paths import Path


def plot_run(
    rows: np.ndarray,
    path: Path,
    out_dir: FsPath,
    title: str,
    *,
    path_error_m: np.ndarray | None = None,
) -> list[FsPath]:
    """Write ``path3d.png``, ``timeseries.png`` and ``error.png``; return their paths.

    ``path_error_m``: eq. (23) per row if the caller has computed it already [m]."""
    figs = RunFigures(title)
    cols = plot_columns(rows)
    out = figs.draw_path_and_series(cols, path.sample(REF_SAMPLES), out_dir)
    d = path_distances(rows, path) if path_error_m is None else path_error_m
    out.append(figs.draw_error(cols, d, out_dir))
    return out
