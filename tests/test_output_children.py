"""``guidesim run`` writes its CSV and plots in child processes (app.output_children): the
same files as in-process, a failure is one line and a non-zero exit, a failed run leaves
no child and no partial CSV."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path as FsPath

import numpy as np
import pytest
from PIL import Image

from app.columns import csv_text
from app.output_children import OutputChildren, OutputError
from app.plots import plot_run
from app.run_figures import FIGURE_FILES, REF_SAMPLES
from app.runner import STREAM_BLOCK, make_config, run_scenario, write_outputs
from app.scenario import parse_scenario

SHORT = {
    "format": "guidesim-scenario",
    "version": 1,
    "name": "short",
    "path": "paper-helix",
    "duration_s": 0.5,
    "set": {"admittance.f_v": 40},
}


def test_children_write_what_this_process_writes(tmp_path: FsPath) -> None:
    """The children get the rows in blocks (the CSV) and as columns (the plots): the CSV
    equals csv_text of all rows, and the PNGs pixel for pixel what plot_run draws from the
    rows in this process."""
    spec = {**SHORT, "duration_s": (2 * STREAM_BLOCK + 123) / 1000}  # blocks and a rest
    sc = parse_scenario(json.dumps(spec))
    children = OutputChildren.start()
    children.setup(sc.name, tmp_path / "child", sc.path.sample(REF_SAMPLES))
    blocks: list[int] = []

    def stream(rows: np.ndarray) -> None:
        blocks.append(len(rows))
        children.csv_rows(rows)

    result = run_scenario(sc, make_config(sc), on_rows=children.rows, stream_rows=stream)
    files = write_outputs(result, tmp_path / "child", children=children)
    assert len(blocks) >= 3 and sum(blocks) == len(result.rows)
    assert [f.name for f in files] == ["trajectory.csv", "summary.json", *FIGURE_FILES]
    assert (tmp_path / "child" / "trajectory.csv").read_text() == csv_text(result.rows)
    assert not (tmp_path / "child" / "trajectory.csv.partial").exists()
    (tmp_path / "here").mkdir()
    plot_run(result.rows, sc.path, tmp_path / "here", sc.name)
    for name in FIGURE_FILES:
        a = np.asarray(Image.open(tmp_path / "child" / name))
        b = np.asarray(Image.open(tmp_path / "here" / name))
        assert a.shape == b.shape and np.array_equal(a, b), name


def test_the_parent_never_waits_for_a_busy_child() -> None:
    """A child reads its input in a thread: blocks of rows far larger than a pipe's buffer
    are all written while nothing has been taken out yet (else the simulation would stall
    on the pipe whenever the child is still formatting the previous block)."""
    import os
    import pickle
    import threading

    from app.output_children import _messages

    r, w = os.pipe()
    with open(r, "rb") as rf, open(w, "wb") as wf:
        messages = _messages(rf)  # not iterated yet: a busy child
        block = np.zeros((STREAM_BLOCK, 39))

        def write() -> None:
            for i in range(4):
                pickle.dump(("csv", block + i), wf, protocol=pickle.HIGHEST_PROTOCOL)
            wf.flush()

        writer = threading.Thread(target=write, daemon=True)
        writer.start()
        writer.join(timeout=60)
        assert not writer.is_alive(), "the writer waited for the reader"
        wf.close()
        got = list(messages)
    assert [m[0] for m in got] == ["csv"] * 4
    assert [float(m[1][0, 0]) for m in got] == [0.0, 1.0, 2.0, 3.0]


OK = [sys.executable, "-c", "pass"]


def test_a_failing_child_is_one_line_error(tmp_path: FsPath) -> None:
    fail = "import sys; sys.stderr.write('first\\nthe reason\\n'); sys.exit(3)"
    for commands in ([[sys.executable, "-c", fail], OK], [OK, [sys.executable, "-c", fail]]):
        children = OutputChildren.start(commands)
        children.setup("x", tmp_path, np.zeros((2, 3)))
        with pytest.raises(OutputError) as err:
            children.finish()
        assert str(err.value) == "outputs: the reason"


def test_a_silent_crash_names_the_exit_code(tmp_path: FsPath) -> None:
    children = OutputChildren.start([[sys.executable, "-c", "import os; os._exit(5)"], OK])
    children.setup("x", tmp_path, np.zeros((2, 3)))
    with pytest.raises(OutputError, match="exit code 5"):
        children.finish()


def test_an_abandoned_run_leaves_no_child_and_no_csv(tmp_path: FsPath) -> None:
    children = OutputChildren.start()
    children.setup("x", tmp_path / "out", np.zeros((2, 3)))
    children.csv_rows(np.zeros((10, 39)))  # some rows formatted, then the run fails
    children.abandon()
    assert all(p.popen.returncode is not None for p in children._procs)
    assert list((tmp_path / "out").iterdir()) == []


def test_a_child_that_sees_its_input_end_deletes_the_partial_csv(tmp_path: FsPath) -> None:
    """The parent died (its pipe closed) after some rows: no trajectory.csv, no partial."""
    children = OutputChildren.start()
    children.setup("x", tmp_path, np.zeros((2, 3)))
    children.csv_rows(np.zeros((10, 39)))
    for p in children._procs:
        p.close_input()
        assert p.popen.wait(timeout=60) == 0
    assert list(tmp_path.iterdir()) == []


def test_cli_plot_failure_is_one_line_and_exit_2(tmp_path: FsPath) -> None:
    """A real failure inside a child: path3d.png cannot be written (it is a directory).
    The CSV the same child writes is complete all the same."""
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
    assert lines[0].startswith("guidesim: error: outputs: IsADirectoryError")
    assert "path3d.png" in lines[0]
    assert (out / "summary.json").exists()
    assert len((out / "trajectory.csv").read_text().splitlines()) == 501


def test_children_import_this_app_not_one_in_the_working_directory(tmp_path: FsPath) -> None:
    """Run from a directory that holds another ``app`` package: the children still run this
    one (the parent is started with -P so that it does too)."""
    scen = tmp_path / "short.json"
    scen.write_text(json.dumps(SHORT))
    (tmp_path / "app").mkdir()
    (tmp_path / "app" / "__init__.py").write_text("raise SystemExit('the wrong app')\n")
    res = subprocess.run(
        [sys.executable, "-P", "-m", "app.cli", "run", str(scen), "--out", "out"],
        capture_output=True,
        text=True,
        timeout=300,
        cwd=tmp_path,
    )
    assert res.returncode == 0, res.stderr
    assert (tmp_path / "out" / "error.png").exists()
