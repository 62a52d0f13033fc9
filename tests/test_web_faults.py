"""The web server under hostile or broken clients (RELIABILITY.md): raw websocket messages
with bad values, an abrupt disconnect mid-drag, a diverging simulation, oversized uploads."""

from __future__ import annotations

import asyncio
import contextlib
import math
import time

import numpy as np
import pytest

from app.scenario import load_scenario
from app.web.bench_serve import _free_port
from app.web.faults import LightClient, wait_for
from app.web.server import SCENE_HZ, WebApp


@pytest.fixture(scope="module")
def app(tmp_path_factory: pytest.TempPathFactory):  # type: ignore[no-untyped-def]
    data = tmp_path_factory.mktemp("data") / "paths"
    with contextlib.redirect_stdout(None):
        a = WebApp(
            load_scenario("helix-cvf"), port=_free_port(), env_map=False, data_dir=str(data)
        ).start()
    yield a
    a.stop()


def run(coro):  # type: ignore[no-untyped-def]
    return asyncio.run(coro)


async def two_clients(app: WebApp) -> tuple[LightClient, LightClient]:
    url = f"ws://127.0.0.1:{app.port}"
    a, b = LightClient(url), LightClient(url)
    await a.connect()
    await b.connect()
    return a, b


BAD_NUMBERS = [math.nan, math.inf, -math.inf, 1e308, -5.0, "abc", [1, 2], None]


@pytest.mark.parametrize("bad", BAD_NUMBERS, ids=repr)
def test_bad_number_refused_last_valid_value_stays(app: WebApp, bad: object) -> None:
    async def main() -> None:
        a, b = await two_clients(app)
        before = app.engine.params.admittance.f_v
        await a.set_value("f_v [N]", bad)
        got = await wait_for(lambda: a.notifications, 3.0)
        assert got is not None, f"no refusal shown for {bad!r}"
        assert "Refused" in str(a.notifications[-1])
        await asyncio.sleep(0.2)
        assert app.engine.params.admittance.f_v == before
        assert app.sim_thread.alive
        assert b.value("f_v [N]") == before and not b.notifications  # b unaffected
        n = b.refreshes
        ok = await wait_for(lambda: b.refreshes > n + 5, 2.0)
        assert ok is not None, (n, b.refreshes, b.closed, b.frames, app.frames, app.engine.playing)
        # a still works: a valid value is taken
        await a.set_value("f_v [N]", 33.0)
        assert await wait_for(lambda: app.engine.params.admittance.f_v == 33.0, 3.0)
        await a.set_value("f_v [N]", before)
        assert await wait_for(lambda: app.engine.params.admittance.f_v == before, 3.0)
        await a.close()
        await b.close()

    run(main())


@pytest.mark.parametrize(
    ("label", "bad"),
    [
        ("controller", "bogus"),
        ("scenario", "../../etc/passwd"),
        ("c_min [N·s/m]", 1e9),
        ("Λ₀ (6 values)", "nan, 1, 1, 1, 1, 1"),
        ("speed [× real time]", math.nan),
    ],
)
def test_bad_option_refused_widgets_restored(app: WebApp, label: str, bad: object) -> None:
    async def main() -> None:
        a, b = await two_clients(app)
        inner, scen = app.engine.inner, app.engine.scenario.name
        good = a.value(label)
        await a.set_value(label, bad)
        assert await wait_for(lambda: a.notifications, 3.0) is not None
        assert app.engine.inner == inner and app.engine.scenario.name == scen
        assert app.engine.params.admittance.c_min == 300.0
        assert all(math.isfinite(x) for x in app.engine.params.smc.lambda0)
        # everyone's widget shows the value in force again
        assert await wait_for(lambda: b.value(label) == good, 3.0) is not None
        assert app.sim_thread.alive
        await a.close()
        await b.close()

    run(main())


def test_updates_of_other_widget_properties_refused(app: WebApp) -> None:
    async def main() -> None:
        a, b = await two_clients(app)
        uuid = a.uuid("controller")
        options = tuple(app.panel.inner.options)
        await a.send({"type": "GuiUpdateMessage", "uuid": uuid, "updates": {"options": ["x"]}})
        assert await wait_for(lambda: a.notifications, 3.0) is not None
        assert tuple(app.panel.inner.options) == options
        stop = a.uuid("Stop recording")
        await a.send({"type": "GuiUpdateMessage", "uuid": stop, "updates": {"disabled": False}})
        await asyncio.sleep(0.2)
        assert app.recording_panel.stop_btn.disabled
        await a.close()
        await b.close()

    run(main())


def test_disconnect_mid_drag_releases_push_within_a_refresh(app: WebApp) -> None:
    async def main() -> float:
        a, b = await two_clients(app)
        await a.drag_start()
        await a.drag_to(tuple(app.snapshot.tcp + np.array([0.05, 0.0, 0.0])))
        assert await wait_for(lambda: app.engine.sim.extra_push.any(), 2.0) is not None
        await a.drag_to((math.nan, 0.0, 0.0))  # a NaN anchor is refused, not applied
        await asyncio.sleep(0.1)
        assert np.all(np.isfinite(app.engine.sim.extra_push))
        t0 = time.perf_counter()
        await a.abort()  # TCP gone, no close handshake
        dt = await wait_for(lambda: not app.engine.sim.extra_push.any(), 2.0)
        released = time.perf_counter()  # before closing b: its close handshake is not the release
        assert dt is not None
        await b.close()
        return released - t0

    dt = run(main())
    print(f"push released {dt * 1e3:.1f} ms after the TCP connection dropped")
    assert dt < 1.0 / SCENE_HZ, f"push released after {dt * 1e3:.1f} ms"


class InjectNaN:
    """Through the engine's command queue (applied between ticks in the sim thread)."""

    client_id = None

    def apply_to(self, engine) -> None:  # type: ignore[no-untyped-def]
        engine.sim.plant.data.qvel[:] = math.nan


class Explode:
    client_id = None

    def apply_to(self, engine) -> None:  # type: ignore[no-untyped-def]
        def boom() -> None:
            raise RuntimeError("injected fault in a tick")

        engine.sim.tick = boom


@pytest.mark.parametrize("fault", [InjectNaN, Explode])
def test_divergence_stops_resets_and_keeps_serving(app: WebApp, fault: type) -> None:
    async def main() -> None:
        a, b = await two_clients(app)
        n0 = app.engine.diverged
        app.put(fault())
        assert await wait_for(lambda: app.engine.diverged > n0, 3.0) is not None
        for c in (a, b):  # every client is told
            assert await wait_for(lambda c=c: c.notifications, 3.0) is not None
            assert "diverged" in str(c.notifications[-1])
        assert app.sim_thread.alive and not app.engine.playing
        data = app.engine.sim.plant.data
        assert np.all(np.isfinite(data.qpos)) and np.abs(data.qvel).max() < 1e-3  # at rest
        await a.click("Play")  # the user carries on
        t = app.engine.total_ticks
        assert await wait_for(lambda: app.engine.total_ticks > t + 200, 3.0) is not None
        n = b.refreshes  # and the scene moves again for everyone
        assert await wait_for(lambda: b.refreshes > n + 5, 2.0) is not None
        await a.close()
        await b.close()

    run(main())


def test_upload_over_the_limit_refused_before_buffering(app: WebApp) -> None:
    from app.library import MAX_UPLOAD_BYTES

    async def main() -> None:
        a, _ = await two_clients(app)
        gui = app.server.gui
        states = gui._current_file_upload_states
        await a.send(
            {
                "type": "FileTransferStartUpload",
                "source_component_uuid": a.uuid("Upload path file (≤ 1 MB)"),
                "transfer_uuid": "t-big",
                "filename": "huge.json",
                "mime_type": "application/json",
                "part_count": 100,
                "size_bytes": MAX_UPLOAD_BYTES * 50,
            }
        )
        assert await wait_for(lambda: a.notifications, 3.0) is not None
        assert "too big" in str(a.notifications[-1]) and "t-big" not in states
        await _.close()
        await a.close()

    run(main())


def test_library_panel_refuses_escaping_names_and_big_uploads(tmp_path) -> None:  # type: ignore[no-untyped-def]
    from app.library import MAX_UPLOAD_BYTES, LibraryError, PathLibrary
    from app.web.library_panel import LibraryOps
    from paths import BUILTIN_PATHS

    lib = PathLibrary(tmp_path / "paths")
    ops = LibraryOps(lib)
    path = lib.load(next(iter(BUILTIN_PATHS)))
    for bad in ("../evil", "/etc/passwd", "..", "a/../../b", "x\x00y", "C:\\win"):
        with pytest.raises(LibraryError):
            ops.save(path, bad)
    with pytest.raises(LibraryError, match="too big"):
        ops.upload("big.json", b" " * (MAX_UPLOAD_BYTES + 1))
    outside = [p for p in tmp_path.rglob("*") if p.is_file() and "paths" not in p.parts]
    assert outside == []
