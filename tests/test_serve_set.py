"""``guidesim serve --set KEY=VALUE``: a starting setting the browser cannot change, kept
when a scenario is loaded; a bad one is refused in one line before anything starts."""

from __future__ import annotations

import subprocess
import sys

import pytest

from app.scenario import load_scenario
from app.web import commands as cmd
from app.web.engine import SimEngine


def test_the_setting_holds_from_the_start_and_over_a_scenario_load() -> None:
    eng = SimEngine(
        load_scenario("helix-cvf"), realism="hardware", overrides={"conditioning.cutoff_hz": "10"}
    )
    assert eng.params.conditioning.cutoff_hz == 10.0
    assert eng.sim.controller.conditioner.params.cutoff_hz == 10.0  # what the loop runs with
    assert eng.realism.profile == "hardware"
    eng.apply(cmd.LoadScenario("helix-fm"))
    assert eng.scenario.name == "helix-fm"
    assert eng.sim.controller.conditioner.params.cutoff_hz == 10.0
    plain = SimEngine(load_scenario("helix-cvf"))
    assert plain.params.conditioning.cutoff_hz == 25.0  # the default, for comparison


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--set", "conditioning.cutoff_hz=abc"], "conditioning.cutoff_hz: expected a number"),
        (["--set", "nosuch.key=1"], "nosuch.key: unknown group 'nosuch'"),
        (["--classroom", "--set", "conditioning.cutoff_hz=10"], "--set: not available"),
    ],
)
def test_a_bad_setting_is_one_line_and_exit_2(args: list[str], message: str) -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "app.cli", "serve", "--port", "0", *args],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("guidesim: error: ") and message in lines[0]
    assert "serving" not in proc.stdout
