"""The camera: every browser's view frames the path and the tool, on demand or following it.

The "View" buttons only queue a :class:`FramePath` or :class:`FollowTool` request; the
publisher thread executes them (:meth:`ViewControl.handle`) and moves the follow cameras
(:meth:`ViewControl.update`). A new browser and a change of path or scenario queue a framing
of every browser (``changing path or scenario re-frames``). The camera is per browser
(viser's ``client.camera``), so one teacher's zoom never moves another's view.

The folder's "Shadows" box (:class:`ShadowSwitch`) switches the shadows the default lights
cast. In software WebGL (a computer without a graphics card, a virtual machine, headless
Chromium) drawing the shadow map is much of a frame: one page of the default scene in
Debian's Chromium on a 2-core machine draws 1.8-3.7 frames/s with shadows and 3.7-6.3
without (``python scripts/page_fps_bench.py``, four runs).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from app.web.framing import FOV_RAD, frame_points
from paths import Path

FRAME_SAMPLES = 200  # path samples the framing looks at
FOLLOW_DEADBAND_M = 2e-4  # the follow camera moves when the tool moved more than this [m]
TOOL_TOP_M = np.array([0.0, 0.0, 0.08])  # the tool body above the TCP, framed too [m]
CONNECT_REFRAME_S = (0.5, 1.5, 3.0)  # a new browser is framed again after these [s]: it
# may still be setting up its canvas and camera when the first framing arrives
DEFAULT_CANVAS = (1280, 800)  # before a browser has reported its canvas size [px]
SHADOWS_LABEL = "Shadows"
SHADOWS_HINT = (
    "The robot's shadow on the floor. Switch it off if the page is slow: without a graphics "
    "card (software rendering) it draws about twice as many frames per second."
)


@dataclass(frozen=True)
class FramePath:
    """Frame the path and the tool in ``client_id``'s view (None: every browser's)."""

    client_id: int | None = None


@dataclass(frozen=True)
class FollowTool:
    """Switch following the tool for ``client_id`` (``on`` None: toggle)."""

    client_id: int
    on: bool | None = None


def path_points(path: Path, n: int = FRAME_SAMPLES) -> np.ndarray:
    """(n, 3) points of ``path`` [m] (world)."""
    return np.array([path.position(s) for s in np.linspace(0.0, 1.0, n)])


class ShadowSwitch:
    """The "Shadows" checkbox of one GUI and the default lights of one scene (viser's
    ``server.gui``/``server.scene`` for every page, or a ``client``'s for one page).

    The checkbox's callback only records the wish; :meth:`apply`, called by the publisher,
    sends the lights when the wish changed."""

    def __init__(self, gui: Any, scene: Any, on: bool = True) -> None:
        self.scene = scene
        self.wanted = bool(on)
        self._sent: bool | None = None
        self.box = gui.add_checkbox(SHADOWS_LABEL, initial_value=self.wanted, hint=SHADOWS_HINT)
        self.box.on_update(lambda e: setattr(self, "wanted", bool(self.box.value)))
        self.apply()

    def apply(self) -> None:
        if self.wanted != self._sent:
            self._sent = self.wanted
            self.scene.configure_default_lights(True, cast_shadow=self.wanted)


class ViewControl:
    """The "View" folder and the per-browser camera state (publisher thread)."""

    def __init__(self, server: Any, ui_put: Callable[[Any], None], shadows: bool = True) -> None:
        self.server = server
        self.following: set[int] = set()
        self._reframe: list[tuple[float, int]] = []  # (wall time, client id) to frame again
        self._ui_put = ui_put
        gui = server.gui
        with gui.add_folder("View"):
            self.frame_btn = gui.add_button(
                "Frame the path",
                hint="Moves your camera so the whole path and the tool fill the view "
                "(your view only; other browsers keep theirs).",
            )
            self.follow_btn = gui.add_button(
                "Follow the tool",
                hint="Switches a camera that keeps the tool in the middle of your view as it "
                "moves; you can still orbit and zoom. Click again to stop following.",
            )
            self.shadows = ShadowSwitch(gui, server.scene, shadows)  # every page's
        self.frame_btn.on_click(lambda e: ui_put(FramePath(e.client_id)))
        self.follow_btn.on_click(
            lambda e: ui_put(FollowTool(e.client_id)) if e.client_id is not None else None
        )
        server.on_client_connect(self._connected)
        server.on_client_disconnect(lambda c: self.following.discard(c.client_id))

    def _connected(self, client: Any) -> None:
        self._ui_put(FramePath(client.client_id))
        now = time.monotonic()
        self._reframe.extend((now + dt, client.client_id) for dt in CONNECT_REFRAME_S)

    def _clients(self, client_id: int | None) -> list[Any]:
        clients = self.server.get_clients()
        if client_id is None:
            return list(clients.values())
        c = clients.get(client_id)
        return [] if c is None else [c]

    def handle(self, c: Any, path: Path, tcp: np.ndarray) -> bool:
        """Execute a view request; False if ``c`` is not one."""
        if isinstance(c, FramePath):
            tool = np.asarray(tcp, dtype=float)
            pts = np.vstack([path_points(path), tool, tool + TOOL_TOP_M])
            for client in self._clients(c.client_id):
                self.frame(client, pts)
            return True
        if isinstance(c, FollowTool):
            on = c.on if c.on is not None else c.client_id not in self.following
            if on:
                self.following.add(c.client_id)
            else:
                self.following.discard(c.client_id)
            for client in self._clients(c.client_id):
                text = "following the tool" if on else "stopped following the tool"
                client.add_notification("View", text, auto_close_seconds=2.0)
            return True
        return False

    @staticmethod
    def frame(client: Any, points: np.ndarray) -> None:
        """Point ``client``'s camera so ``points`` fill its free view."""
        cam = client.camera
        w = int(getattr(cam, "image_width", 0) or 0) or DEFAULT_CANVAS[0]
        h = int(getattr(cam, "image_height", 0) or 0) or DEFAULT_CANVAS[1]
        pose = frame_points(points, w, h)
        with client.atomic():
            cam.fov = FOV_RAD
            cam.up_direction = tuple(pose.up)
            cam.position = tuple(pose.position)
            cam.look_at = tuple(pose.look_at)

    def update(self, tcp: np.ndarray) -> None:
        """Follow cameras: shift each so it looks at the tool, keeping its orbit offset;
        queue the repeated framings of new browsers that are due; the shadows switched."""
        self.shadows.apply()
        if self._reframe:
            now = time.monotonic()
            due = [cid for t, cid in self._reframe if t <= now]
            self._reframe = [(t, cid) for t, cid in self._reframe if t > now]
            for cid in due:
                self._ui_put(FramePath(cid))
        if not self.following:
            return
        tcp = np.asarray(tcp, dtype=float)
        for cid in list(self.following):
            client = self.server.get_clients().get(cid)
            if client is None:
                self.following.discard(cid)
                continue
            cam = client.camera
            delta = tcp - np.asarray(cam.look_at, dtype=float)
            if float(np.linalg.norm(delta)) < FOLLOW_DEADBAND_M:
                continue
            with client.atomic():
                cam.position = tuple(np.asarray(cam.position, dtype=float) + delta)
                cam.look_at = tuple(tcp)
