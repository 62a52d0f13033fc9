"""One force gizmo per browser: drag it and a spring pulls the tool toward it.

The gizmo sits at the hand point on the tool (``Simulation.extra_push_at``, on the tool's
body above the tip; the spring acts there) with its axes along the path's t (red), n
(green), b (blue), so a drag along the red arrow pushes along the path and a drag along the
others pushes across it.

Each client gets its own transform gizmo (in ``client.scene``, so drags of different
browsers never fight) with a label showing its spring force in newtons. The drag callback
is ``async`` so start/update/end reach the command queue in order; on ``end`` the push is
released and the gizmo snaps back to the TCP. A disconnect releases the client's push.
"""

from __future__ import annotations

import threading
from collections.abc import Callable

import numpy as np
import viser

from app.web import commands as cmd
from app.web.robot_view import wxyz_from_matrix
from app.web.snapshot import Snapshot, hand_point

GIZMO_SCALE = 0.15  # drawn size [m]


class ClientGizmo:
    """The gizmo, its force label and drag state of one client."""

    def __init__(self, client: viser.ClientHandle, tcp: np.ndarray, put: Callable) -> None:
        self.client = client
        self.dragging = False
        self.handle = client.scene.add_transform_controls(
            "/hand",
            scale=GIZMO_SCALE,
            disable_rotations=True,
            disable_sliders=True,
            depth_test=False,
            position=(float(tcp[0]), float(tcp[1]), float(tcp[2])),
        )
        self.label = client.scene.add_label("/hand/force", "0.0 N", position=(0.03, 0.03, 0.05))
        cid = client.client_id

        @self.handle.on_update
        async def _(event: viser.TransformControlsEvent) -> None:
            pos = np.array(event.target.position, dtype=float)
            if event.phase == "start":
                self.dragging = True
                put(cmd.HandGrab(cid, pos))
            elif event.phase == "update":
                if self.dragging:
                    put(cmd.HandMove(cid, pos))
            else:
                self.dragging = False
                put(cmd.HandRelease(cid))

    def update(self, snap: Snapshot) -> None:
        f = snap.hand_forces.get(self.client.client_id)
        text = f"{np.linalg.norm(f):.1f} N" if f is not None and self.dragging else "push me"
        if self.label.text != text:
            self.label.text = text
        if not self.dragging:  # axes x, y, z = the path's t, n, b at the current s
            self.handle.position = hand_point(snap)
            self.handle.wxyz = wxyz_from_matrix(snap.R_tnb)


class Gizmos:
    """Creates a gizmo for each client as it connects; drops it (and its push) on leave."""

    def __init__(self, server: viser.ViserServer, put: Callable, tcp: Callable) -> None:
        self._put = put
        self._tcp = tcp
        self._lock = threading.Lock()
        self.by_client: dict[int, ClientGizmo] = {}
        server.on_client_connect(self._connect)
        server.on_client_disconnect(self._disconnect)

    def _connect(self, client: viser.ClientHandle) -> None:
        g = ClientGizmo(client, self._tcp(), self._put)
        with self._lock:
            self.by_client[client.client_id] = g

    def _disconnect(self, client: viser.ClientHandle) -> None:
        with self._lock:
            self.by_client.pop(client.client_id, None)
        self._put(cmd.HandRelease(client.client_id))

    def update(self, snap: Snapshot) -> None:
        with self._lock:
            gizmos = list(self.by_client.values())
        for g in gizmos:
            with g.client.atomic():
                g.update(snap)
