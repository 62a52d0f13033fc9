"""``guidesim run`` draws its plots in a child process (app.plot_child): the same PNGs as the
in-process plots, a failure is one line and a non-zero exit, a failed run leaves no child."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path as FsPath

import numpy as np
import pytest
from PIL import Image

from app.plot_child import PlotChild, PlotError
from app.plots import plot_run
from app.run_figures import FIGURE_FILES, REF_SAMPLES
from app.runner import make_config, run_scenario, write_outputs
from app.scenario import parse_scenario

SHORT = {
    "format": "guidesim-scenario",
    "version": 1,
    "name": "short",
    "path": "paper-helix",
    "duration_s": 0.5,
    "set": {"admittance.f_v": 40},
}


def test_child_pngs_equal_the_in_process_plots(tmp_path: FsPath) -> None:
    """The child draws from the columns it was sent: pixel for pixel what plot_run draws
    from the rows in this process (an independent path through the same figure code)."""
    sc = parse_scenario(json.dumps(SHORT))
    child = PlotChild.start()
    child.setup(sc.name, tmp_path / "child", sc.path.sample(REF_SAMPLES))
    result = run_scenario(sc, make_config(sc), on_rows=child.rows)
    files = write_outputs(result, tmp_path / "child", plot_child=child)
    assert [f.name for f in files[2:]] == list(FIGURE_FILES)
    (tmp_path / "here").mkdir()
    plot_run(result.rows, sc.path, tmp_path / "here", sc.name)
    for name in FIGURE_FILES:
        a = np.asarray(Image.open(tmp_path / "child" / name))
        b = np.asarray(Image.open(tmp_path / "here" / name))
        assert a.shape == b.shape and np.array_equal(a, b), name


OK = [sys.executable, "-c", "pass"]


def test_a_failing_child_is_one_line_error(tmp_path: FsPath) -> None:
    fail = "import sys; sys.stderr.write('first\\nthe reason\\n'); sys.exit(3)"
    for commands in ([[sys.executable, "-c", fail], OK], [OK, [sys.executable, "-c", fail]]):
        child = PlotChild.start(commands)
        child.setup("x", tmp_path, np.zeros((2, 3)))
        with pytest.raises(PlotError) as err:
            child.finish()
        assert str(err.value) == "plots: the reason"


def test_a_silent_crash_names_the_exit_code(tmp_path: FsPath) -> None:
    child = PlotChild.start([[sys.executable, "-c", "import os; os._exit(5)"], OK])
    child.setup("x", tmp_path, np.zeros((2, 3)))
    with pytest.raises(PlotError, match="exit code 5"):
        child.finish()


def test_an_abandoned_child_ends_without_writing(tmp_path: FsPath) -> None:
    child = PlotChild.start()
    child.setup("x", tmp_path / "out", np.zeros((2, 3)))
    child.abandon()
    assert all(p.popen.returncode is not None for p in child._procs)
    assert not (tmp_path / "out").exists()


def test_cli_plot_failure_is_one_line_and_exit_2(tmp_path: FsPath) -> None:
    """A real failure inside a child: path3d.png cannot be written (it is a directory)."""
    scen = tmp_path / "short.json"
    scen.write_text(json.dumps(SHORT))
    out = tmp_path / "out"
    (out / "path3d.png").mkdir(parents=True)
    res = subprocess.run(
        [sys.executable, "-m", "app.cli", "run", str(scen), "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert res.returncode == 2
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1, res.stderr
    assert lines[0].startswith("guidesim: error: plots: IsADirectoryError")
    assert "path3d.png" in lines[0]
    assert (out / "trajectory.csv").exists() and (out / "summary.json").exists()
