"""Recording through the engine: record → stop → save → load → replay equals the live rows."""

from __future__ import annotations

import numpy as np

from app.recorder import Recorder
from app.scenario import load_scenario
from app.session import SessionPlayback, load_session, replay, save_session
from app.web import commands as cmd
from app.web.engine import SimEngine
from app.web.recording_panel import (
    BackToLive,
    PlaybackView,
    ShowFrame,
    StartRecording,
    StopRecording,
    sessions_dir_for,
)


def test_record_save_load_replay_rows_equal_live(tmp_path) -> None:
    eng = SimEngine(load_scenario("helix-cvf"))
    for _ in range(300):
        eng.tick()
    eng.sim.recorder = Recorder(5000)  # live rows, to compare (the web sim records none)
    s0: list[float] = []
    eng.apply(StartRecording("demo", None, s0.append))
    assert eng.recording is not None and 0 < s0[0] < 1
    assert eng.sim.recorder.n == 0  # restarted at rest at its current s
    for i in range(1500):
        if i == 100:
            eng.apply(cmd.HandGrab(1, eng.sim.plant.tcp_true.copy()))
        if 100 < i < 600 and i % 10 == 0:
            eng.apply(cmd.HandMove(1, eng.sim.plant.tcp_true + np.array([0.03, 0.02, 0.0])))
        if i == 600:
            eng.apply(cmd.HandRelease(1))
        if i == 700:
            eng.apply(cmd.SetSettings({"admittance.c_min": 400}))  # a ramp: apply_params
        if i == 1100:
            eng.apply(cmd.SetInner("pd-gravity"))
        eng.tick()
    live = eng.sim.recorder.rows.copy()
    box: list = []
    eng.apply(StopRecording(None, box.append))
    session = box[0]
    assert eng.recording is None and session.ticks == 1500
    kinds = {k for _, k, _ in session.events}
    assert {"push", "params", "inner"} <= kinds
    assert session.clients and "browser-1" in session.clients
    file = sessions_dir_for(tmp_path / "paths") / "demo.json"
    file.parent.mkdir(parents=True)
    save_session(session, file)
    assert file.parent == tmp_path / "sessions"
    rows = replay(load_session(file)).rows
    assert rows.shape == live.shape
    assert np.array_equal(rows, live)  # exact


def test_playback_frame_pauses_live_and_back_to_live() -> None:
    eng = SimEngine(load_scenario("helix-cvf"))
    eng.apply(StartRecording("short"))
    for _ in range(400):
        eng.tick()
    box: list = []
    eng.apply(StopRecording(None, box.append))
    view = PlaybackView(SessionPlayback(box[0]), eng.sim.plant.model)
    snap, fr = view.snapshot_at(0.2)
    assert fr["index"] == 199
    np.testing.assert_allclose(snap.tcp, fr["tcp"])
    assert snap.body_xpos.shape == eng.last.body_xpos.shape
    # the tool body's pose from the replayed qpos matches the logged TCP within cm
    assert np.min(np.linalg.norm(snap.body_xpos - snap.tcp, axis=1)) < 0.2
    eng.apply(ShowFrame(snap))
    assert not eng.playing and eng.snapshot() is snap
    eng.apply(BackToLive())
    assert eng.playing and eng.snapshot() is not snap


def test_replay_plots_show_the_window_ending_at_the_scrubbed_instant():
    import numpy as np

    from app.recorder import INDEX
    from app.session import SessionPlayback, SessionRecording
    from app.simulation import Simulation
    from app.web.recording_panel import PlaybackView
    from paths import paper_helix

    sim = Simulation(paper_helix(), record=True)
    rec = SessionRecording()
    rec.start(sim, scenario_name="plots")
    for _ in range(3000):
        sim.tick()
    session = rec.stop()
    rows = sim.recorder.rows.copy()
    view = PlaybackView(SessionPlayback(session, rows), sim.plant.model)
    hist = view.history_at(2.0)
    series = hist.series()
    assert 50 <= len(series) <= hist.n
    assert series[-1, 0] == rows[view.pb.index_at(2.0), INDEX["t"]]  # ends at the instant
    assert np.all(np.diff(series[:, 0]) > 0)
    i = view.pb.index_at(series[0, 0])
    assert series[0, 1] == rows[i, INDEX["s"]]  # s column comes from the recording


def test_panel_downloads_the_session_and_its_csv(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """The single-robot Recording panel through a light websocket client: Record, Stop
    recording, then Download session sends the recorded session file and Download trajectory
    CSV its replayed rows, one per 1 ms tick."""
    import asyncio
    import contextlib
    import io

    from app.web.bench_serve import _free_port
    from app.web.faults import LightClient, wait_for
    from app.web.server import WebApp

    with contextlib.redirect_stdout(None):
        app = WebApp(
            load_scenario("helix-cvf"),
            port=_free_port(),
            env_map=False,
            data_dir=str(tmp_path / "paths"),
        ).start()
    panel = app.recording_panel

    async def fetch(c: LightClient, label: str) -> tuple[str, bytes]:
        n = len(c.downloads)
        await c.click(label)
        assert await wait_for(lambda: len(c.downloads) > n, 60.0, poll=0.05) is not None
        return c.downloads[n]

    async def main() -> tuple[tuple[str, bytes], tuple[str, bytes]]:
        c = LightClient(f"ws://127.0.0.1:{app.port}")
        await c.connect(timeout=30.0)
        await c.click("Record")
        assert await wait_for(lambda: panel.recording, 10.0) is not None
        await asyncio.sleep(1.0)
        await c.click("Stop recording")
        assert await wait_for(lambda: panel.session is not None, 10.0) is not None
        files = await fetch(c, "Download session"), await fetch(c, "Download trajectory CSV")
        await c.close()
        return files

    try:
        (json_name, json_data), (csv_name, csv_data) = asyncio.run(main())
    finally:
        app.stop()
    session = panel.session
    assert session is not None and session.ticks > 500
    assert (json_name, json_data) == ("demo.json", session.to_bytes())
    assert csv_name == "demo-trajectory.csv"
    t = np.genfromtxt(io.BytesIO(csv_data), delimiter=",", names=True)["t"]
    assert len(t) == session.ticks and np.allclose(np.diff(t), session.dt, rtol=0, atol=1e-9)
