"""Where a classroom page's refresh goes: CPU per robot-pose update with one real client.

    python scripts/page_update_bench.py [--updates 400]

Starts a Viser server, connects one websocket client in a child process (it reads and
drops every message, as a page would render them), and moves the arm through 50 snapshots
of a running helix-cvf session, 100 Hz, with (a) mjviser's ``ViserMujocoScene`` and (b)
guidesim's :class:`~app.web.robot_view.RobotView`. It prints the server process's CPU per
update (the calling thread plus Viser's event loop that serialises and sends), less the
CPU the idle server burns in the same time, and the messages each update sends.
"""

from __future__ import annotations

import argparse
import asyncio
import multiprocessing
import socket
import time
from typing import Any


def _client(port: int, seconds: float) -> None:
    import websockets

    from app.web import faults

    async def main() -> None:
        proto = f"viser-v{__import__('viser').__version__}"
        async with websockets.connect(
            f"ws://127.0.0.1:{port}",
            subprotocols=[proto],  # type: ignore[list-item]
            max_size=None,
        ) as ws:
            holder: Any = type("Holder", (), {"ws": ws})()
            await faults.LightClient.send(holder, faults.CAMERA)  # counted as connected
            t_end = time.time() + seconds
            while time.time() < t_end:
                try:
                    await asyncio.wait_for(ws.recv(), timeout=1.0)
                except (TimeoutError, asyncio.TimeoutError):
                    continue

    asyncio.run(main())


def _cpu_per_update(update: Any, snaps: list[Any], n: int, period_s: float = 0.01) -> float:
    c0 = time.process_time()
    for k in range(n):
        update(snaps[k % len(snaps)])
        time.sleep(period_s)
    time.sleep(0.2)
    busy = time.process_time() - c0
    c0 = time.process_time()
    for _ in range(n):
        time.sleep(period_s)
    time.sleep(0.2)
    idle = time.process_time() - c0
    return (busy - idle) / n


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--updates", type=int, default=400)
    args = ap.parse_args()

    import viser
    from mjviser import ViserMujocoScene

    from app.scenario import load_scenario
    from app.web.engine import SimEngine
    from app.web.robot_view import RobotView

    eng = SimEngine(load_scenario("helix-cvf"))
    model = eng.sim.plant.model
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    server = viser.ViserServer(port=port, verbose=False)
    clients: list[Any] = []
    server.on_client_connect(clients.append)
    proc = multiprocessing.get_context("spawn").Process(
        target=_client, args=(port, 5.0 + 0.03 * args.updates), daemon=True
    )
    proc.start()
    while not clients:
        time.sleep(0.05)
    client = clients[0]
    snaps = []
    for _ in range(50):
        for _ in range(20):
            eng.tick()
        eng.snapshot()
        snaps.append(eng.last)
    old = ViserMujocoScene(client, model, num_envs=1)  # type: ignore[arg-type]
    old.camera_tracking_enabled = False
    new = RobotView(client.scene, model, root="/lean")
    time.sleep(1.0)

    conn = client._websock_connection  # the benchmark counts what leaves
    queue_message = conn.queue_message
    sent = [0]

    def counting(message: Any) -> None:
        sent[0] += 1
        queue_message(message)

    conn.queue_message = counting

    def with_old(s: Any) -> None:
        with client.atomic():
            old.update_from_arrays(s.body_xpos[None], s.body_xmat[None])

    def with_new(s: Any) -> None:
        with client.atomic():
            new.update(s.body_xpos, s.body_xmat)

    for name, fn in (("mjviser ViserMujocoScene", with_old), ("guidesim RobotView", with_new)):
        sent[0] = 0
        us = _cpu_per_update(fn, snaps, args.updates) * 1e6
        print(f"{name}: {us:.0f} µs CPU per update, {sent[0] / args.updates:.1f} messages each")
    server.stop()
    proc.terminate()


if __name__ == "__main__":
    main()
