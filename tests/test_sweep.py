"""guidesim sweep: spec validation (no Ray), and on a real local Ray an interrupted sweep
resumed gives the same table as an uninterrupted one."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path as FsPath

import numpy as np
import pytest

from app.cli import main
from app.sweep import TIMING, read_table, run_sweep
from app.sweep_spec import expand, load_spec, n_runs, parse_spec

ROOT = FsPath(__file__).resolve().parent.parent
SPEC = {
    "format": "guidesim-sweep",
    "version": 1,
    "name": "tiny",
    "source": "linear",
    "duration_s": 0.6,
    "inner": ["smc", "computed-torque"],
    "grid": {"realism.mass_error": [0.0, 0.2, 0.4], "admittance.f_v": [40.0]},
    "seeds": [0],
}


def _write(tmp_path: FsPath, spec: dict, name: str = "spec.json") -> FsPath:
    file = tmp_path / name
    file.write_text(json.dumps(spec))
    return file


@pytest.mark.parametrize(
    ("edit", "needle"),
    [
        (lambda d: d.update(format="guidesim-scenario"), "format"),
        (lambda d: d.update(version=9), "version"),
        (lambda d: d.update(inner=[]), "inner"),
        (lambda d: d["grid"].update({"admittance.nope": [1.0]}), "grid.admittance.nope"),
        (lambda d: d["grid"].update({"realism.mass_error": [0.0, 5.0]}), "mass_error"),
        (lambda d: d["grid"].update({"smc.kappa": []}), "grid.smc.kappa"),
        (lambda d: d.update(source="no-such-scenario.json"), "source"),
        (lambda d: d.update(realism=["lab"]), "realism"),
        (lambda d: d.update(extra=1), "extra"),
        (lambda d: d.update(random={"samples": 2, "ranges": {"smc.dbar": [3.0, 1.0]}}), "lo"),
        (lambda d: d.update(inner=["smc", "nope"]), "'nope'"),  # preflight: real code path
    ],
)
def test_bad_spec_is_a_one_line_error(tmp_path: FsPath, capsys, edit, needle) -> None:  # type: ignore[no-untyped-def]
    spec = json.loads(json.dumps(SPEC))
    edit(spec)
    file = _write(tmp_path, spec)
    assert main(["sweep", str(file), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and needle in err, err
    assert not (tmp_path / "out" / "sweep.csv").exists()


def test_not_json_and_bad_plot_are_one_line(tmp_path: FsPath, capsys) -> None:  # type: ignore[no-untyped-def]
    bad = tmp_path / "bad.json"
    bad.write_text("{nope")
    assert main(["sweep", str(bad), "--out", str(tmp_path / "o")]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1
    good = _write(tmp_path, SPEC)
    args = ["sweep", str(good), "--out", str(tmp_path / "o"), "--plot", "rmse:inner:seed"]
    assert main(args) == 2
    assert "unknown figure" in capsys.readouterr().err


def test_expansion_counts_and_random_samples(tmp_path: FsPath) -> None:
    spec = json.loads(json.dumps(SPEC))
    spec["seeds"] = [0, 1]
    spec["random"] = {"samples": 5, "seed": 3, "ranges": {"realism.ft_noise_n": [0.5, 2.0]}}
    parsed = parse_spec(json.dumps(spec), "s", tmp_path)
    cases = expand(parsed)
    assert len(cases) == n_runs(parsed) == 2 * 3 * 1 * 5 * 2
    assert len({c.key for c in cases}) == len(cases)
    noise = sorted({dict(c.overrides)["realism.ft_noise_n"] for c in cases})
    assert len(noise) == 5 and all(0.5 <= v <= 2.0 for v in noise)
    again = expand(parse_spec(json.dumps(spec), "s", tmp_path))
    assert [c.key for c in again] == [c.key for c in cases]  # seeded: reproducible


def _comparable(file: FsPath) -> list[dict[str, str]]:
    header, rows = read_table(file)
    assert header is not None
    return [{k: v for k, v in r.items() if k not in TIMING} for r in rows]


@pytest.mark.slow
def test_interrupted_sweep_resumes_to_the_same_table(tmp_path: FsPath) -> None:
    spec_file = _write(tmp_path, SPEC)
    spec = load_spec(str(spec_file))
    n = n_runs(spec)
    # uninterrupted, in this process
    full = run_sweep(spec, tmp_path / "full", jobs=2, progress=False)
    assert full.ran == n and full.failed == 0 and full.ray_start_s > 0
    # interrupted: the command in a subprocess, Ctrl-C once some rows are written
    out = tmp_path / "cut"
    cmd = [sys.executable, "-m", "app.cli", "sweep", str(spec_file), "--out", str(out)]
    proc = subprocess.Popen([*cmd, "--jobs", "1"], cwd=ROOT, env=os.environ.copy())
    table = out / "sweep.csv"
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and proc.poll() is None:
        if table.exists() and len(read_table(table)[1]) >= 2:
            proc.send_signal(signal.SIGINT)
            break
        time.sleep(0.02)
    assert proc.wait(timeout=60) != 0  # interrupted, not finished
    done = len(read_table(table)[1])
    assert 2 <= done < n
    # resumed: only the missing runs
    again = run_sweep(spec, out, jobs=2, progress=False)
    assert again.skipped == done and again.ran == n - done
    assert _comparable(table) == _comparable(full.table)
    # a third call has nothing to do and does not start Ray
    idle = run_sweep(spec, out, progress=False)
    assert idle.ran == 0 and idle.ray_start_s == 0.0
    rmse = {r["inner"] + r["set:realism.mass_error"]: r["rmse_path_mm"] for r in _comparable(table)}
    assert rmse["smc0.0"] != rmse["computed-torque0.0"]
    assert np.isfinite([float(v) for v in rmse.values()]).all()


def test_a_case_carries_its_admittance_law_and_old_keys_stay() -> None:
    from app.sweep_run import Case, execute

    paper = Case("helix-fam", "helix-fam", duration_s=6.0)
    other = Case("helix-fam", "helix-fam", duration_s=6.0, admittance="constant-damping")
    assert "admittance" not in paper.inputs()  # sweep tables written before still resume
    assert other.inputs()["admittance"] == "constant-damping" and other.key != paper.key
    a, b = execute(paper), execute(other)
    assert a.ok and b.ok
    assert (a.summary["admittance"], b.summary["admittance"]) == ("paper", "constant-damping")
