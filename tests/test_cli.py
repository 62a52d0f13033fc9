"""The ``guidesim`` command line as a user runs it: files written, one-line errors, exit codes."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from app.recorder import COLUMNS

REQUIRED = (
    "t",
    "s",
    "x",
    "y",
    "z",
    "xd",
    "yd",
    "zd",
    *(f"q{i}" for i in range(1, 7)),
    *(f"qd{i}" for i in range(1, 7)),
    "fx",
    "fy",
    "fz",
    "ft",
    "fn",
    "fb",
    "v",
    "c",
    "mode",
)


def guidesim(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "app.cli", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=300,
    )


@pytest.fixture
def short_scenario(tmp_path: Path) -> Path:
    f = tmp_path / "short.json"
    f.write_text(
        json.dumps(
            {
                "format": "guidesim-scenario",
                "version": 1,
                "name": "short",
                "path": "paper-helix",
                "duration_s": 1.0,
                "set": {"admittance.f_v": 40},
                "pushes": [
                    {
                        "start_s": 0.5,
                        "end_s": 0.9,
                        "frame": "tnb",
                        "direction": [1, 0, 0],
                        "magnitude_n": 20,
                    }
                ],
            }
        )
    )
    return f


def test_run_writes_trajectory_summary_and_plots(tmp_path, short_scenario):
    out = tmp_path / "out"
    res = guidesim("run", str(short_scenario), "--out", str(out), "--seed", "2")
    assert res.returncode == 0, res.stderr
    header = (out / "trajectory.csv").read_text().splitlines()[0].split(",")
    assert header == list(COLUMNS)
    assert set(REQUIRED) <= set(header)
    data = np.loadtxt(out / "trajectory.csv", delimiter=",", skiprows=1)
    assert data.shape == (1000, len(COLUMNS))
    summary = json.loads((out / "summary.json").read_text())
    for key in (
        "duration_s",
        "wall_s",
        "rmse_path_mm",
        "rmse_cart_mm",
        "rmse_joint_mrad",
        "max_speed_mps",
        "realism",
    ):
        assert key in summary
    assert len(summary["rmse_cart_mm"]) == 3 and len(summary["rmse_joint_mrad"]) == 6
    assert summary["seed"] == 2
    for png in ("path3d.png", "timeseries.png", "error.png"):
        assert (out / png).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_set_and_inner_reach_the_run(tmp_path, short_scenario):
    out = tmp_path / "o"
    res = guidesim(
        "run",
        str(short_scenario),
        "--out",
        str(out),
        "--no-plots",
        "--inner",
        "computed-torque",
        "--set",
        "admittance.c_min=400",
        "--set",
        "realism.mass_error=0.1",
    )
    assert res.returncode == 0, res.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert summary["inner"] == "computed-torque"
    assert summary["params"]["admittance"]["c_min"] == 400
    assert summary["realism"]["mass_error"] == 0.1
    assert not (out / "path3d.png").exists()


@pytest.mark.parametrize(
    "args, needle",
    [
        (["--set", "admittance.c_min=2000"], "admittance.c_min: must be <= c_max"),
        (["--set", "smc.c1=1,2"], "smc.c1: expected 6 numbers"),
        (["--set", "nope.x=1"], "unknown group"),
        (["--set", "admittance.tau=nan"], "must be finite"),
        (["--set", "admittance.c_min"], "expected KEY=VALUE"),
    ],
)
def test_bad_settings_exit_2_with_one_line(tmp_path, short_scenario, args, needle):
    res = guidesim("run", str(short_scenario), "--out", str(tmp_path / "x"), *args)
    assert res.returncode == 2
    assert needle in res.stderr
    assert len(res.stderr.strip().splitlines()) == 1
    assert "Traceback" not in res.stderr


@pytest.mark.parametrize(
    "content, needle",
    [
        ("{not json", "invalid JSON"),
        (b"\xff\xfe\x00garbage", "not UTF-8"),
        ('{"format": "guidesim-scenario", "version": 9}', "unsupported version"),
        (
            '{"format": "guidesim-scenario", "version": 1, "name": "x", "path": "paper-line",'
            ' "duration_s": -1}',
            "duration_s",
        ),
        (
            '{"format": "guidesim-scenario", "version": 1, "name": "x", "path": "nowhere.json",'
            ' "duration_s": 1}',
            "path:",
        ),
        (
            '{"format": "guidesim-scenario", "version": 1, "name": "x", "path": "paper-line",'
            ' "duration_s": 1, "pushes": [{"start_s": 0, "end_s": 1, "direction": [0, 0, 0],'
            ' "magnitude_n": 1}]}',
            "pushes.0.direction",
        ),
        ("[1, 2]", "JSON object"),
    ],
)
def test_bad_scenario_files_exit_2_with_one_line(tmp_path, content, needle):
    f = tmp_path / "bad.json"
    if isinstance(content, bytes):
        f.write_bytes(content)
    else:
        f.write_text(content)
    res = guidesim("run", str(f), "--out", str(tmp_path / "x"))
    assert res.returncode == 2, res.stdout
    assert needle in res.stderr, res.stderr
    assert len(res.stderr.strip().splitlines()) == 1


def test_validate_path_reachable_and_not(tmp_path):
    good = tmp_path / "good.json"
    good.write_text(
        json.dumps(
            {
                "format": "guidesim-path",
                "version": 1,
                "name": "arc",
                "type": "circle",
                "params": {"center": [0.3, 0.3, 0.2], "radius": 0.05},
            }
        )
    )
    res = guidesim("validate-path", str(good))
    assert res.returncode == 0, res.stderr
    assert "reachable" in res.stdout and "circle" in res.stdout
    far = tmp_path / "far.json"
    far.write_text(
        json.dumps(
            {
                "format": "guidesim-path",
                "version": 1,
                "name": "far",
                "type": "line",
                "params": {"start": [0.3, 0.3, 0.2], "end": [1.5, 0.3, 0.2]},
            }
        )
    )
    res = guidesim("validate-path", str(far))
    assert res.returncode == 0
    assert "NOT reachable" in res.stdout and "s=" in res.stdout
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "guidesim-path", "version": 1, "type": "circle"}')
    res = guidesim("validate-path", str(bad))
    assert res.returncode == 2
    assert len(res.stderr.strip().splitlines()) == 1 and "Traceback" not in res.stderr
