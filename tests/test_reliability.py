"""Server life cycle and load (RELIABILITY.md): live values checked on the server, a clean
stop on SIGTERM (port freed, recording flushed, exit 0), and a short soak."""

from __future__ import annotations

import asyncio
import math
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path

import pytest

from app.scenario import load_scenario
from app.web import commands as cmd
from app.web.bench_serve import _free_port
from app.web.engine import CommandError, SimEngine, check_live_values, live_keys
from app.web.faults import LightClient

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.parametrize(
    "values",
    [
        {"admittance.f_v": math.nan},
        {"admittance.f_v": 1e308},
        {"admittance.f_v": 201.0},
        {"admittance.c_max": 1e9},
        {"smc.lambda0": "1, 2, 3, 4, 5, inf"},
        {"smc.ks": (1.0, 2.0, 3.0, 4.0, 5.0, 1e300)},
        {"admittance.f_th": object()},
    ],
    ids=repr,
)
def test_live_values_checked_on_the_server(values: dict) -> None:
    with pytest.raises(CommandError):
        check_live_values(values)


def test_defaults_and_presets_are_within_the_live_ranges() -> None:
    from app.web.gui import PRESETS

    eng = SimEngine(load_scenario("helix-cvf"))
    for key in live_keys():
        check_live_values({key: eng.setting_value(key)})
    for preset in PRESETS.values():
        check_live_values(preset)


def test_shutdown_flushes_a_recording(tmp_path: Path) -> None:
    from app.session import load_session
    from app.web.recording_panel import StartRecording

    eng = SimEngine(load_scenario("helix-cvf"))
    eng.apply(StartRecording("shut down"))
    for _ in range(200):
        eng.tick()
    file = eng.shutdown(tmp_path / "sessions")
    assert file is not None and file.parent == tmp_path / "sessions"
    assert load_session(file).ticks >= 200
    assert eng.recording is None and eng.shutdown(tmp_path) is None


def _port_free(port: int) -> bool:
    with socket.socket() as s:
        s.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)  # as servers (and viser) do
        try:
            s.bind(("127.0.0.1", port))
        except OSError:
            return False
        return True


def test_sigterm_stops_cleanly_port_freed_recording_saved(tmp_path: Path) -> None:
    port = _free_port()
    data = tmp_path / "paths"
    proc = subprocess.Popen(
        [sys.executable, "-m", "app.cli", "serve", "--port", str(port), "--data-dir", str(data)],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    try:
        t_end = time.monotonic() + 60
        line = ""
        while "serving" not in line and time.monotonic() < t_end:
            line = proc.stdout.readline()  # type: ignore[union-attr]
            assert line or proc.poll() is None, "server exited early"

        async def record() -> None:
            c = LightClient(f"ws://127.0.0.1:{port}")
            await c.connect()
            await c.click("Record")
            await asyncio.sleep(1.5)  # recording for ~1.5 s
            await c.close()

        asyncio.run(record())
        proc.send_signal(signal.SIGTERM)
        out, _ = proc.communicate(timeout=20)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 0, out
    assert "Traceback" not in out, out
    # every thread it started was joined: the normal teardown, not the os._exit fallback
    assert "still running" not in out, out
    saved = list((tmp_path / "sessions").glob("*.json"))
    assert len(saved) == 1, out
    from app.session import load_session

    assert load_session(saved[0]).duration_s > 0.5
    assert _port_free(port)


def test_sigint_exit_code_zero(tmp_path: Path) -> None:
    port = _free_port()
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "app.cli",
            "serve",
            "--port",
            str(port),
            "--data-dir",
            str(tmp_path / "paths"),
        ],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    line = ""
    while "serving" not in line:
        line = proc.stdout.readline()  # type: ignore[union-attr]
        assert line or proc.poll() is None
    os.kill(proc.pid, signal.SIGINT)
    out, _ = proc.communicate(timeout=20)
    assert proc.returncode == 0 and "Traceback" not in out, out
    assert "still running" not in out, out  # all threads joined (no os._exit fallback)
    assert _port_free(port)


def test_short_soak_holds() -> None:
    from app.web.soak import run_soak

    res = run_soak(minutes=0.4, clients=3, warmup=10.0)
    assert res["ok"], res["failures"]
    # >= 30 Hz on an idle machine; 25 leaves room for a busy 2-core CI box
    assert res["f_v_changes"] >= 3 and res["min_refresh_hz"] >= 25.0
    assert res["rss_growth_mb"] < 50 and res["real_time_factor"] >= 0.99


def test_unknown_command_is_refused_not_fatal() -> None:
    eng = SimEngine(load_scenario("helix-cvf"))
    eng.apply(cmd.SetInner("bogus"))
    ev = eng.outbox.get_nowait()
    assert isinstance(ev, cmd.Refused) and "bogus" in ev.message
