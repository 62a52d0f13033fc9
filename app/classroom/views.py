"""What one page shows: its own robot scene (``client.scene``) and its own panel
(``client.gui``). Nothing in here is shared between pages, so each student sees their own
simulation; the publisher (:mod:`app.classroom.app`) calls :meth:`RobotScene.update` with the
snapshot the page should show (its own session, or the one the teacher shows to all).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import mujoco
import numpy as np
import viser

from app.web import commands as cmd
from app.web.gizmos import ClientGizmo
from app.web.gui import PRESETS
from app.web.robot_view import RobotView
from app.web.scene import PATH_SAMPLES, TNB_LENGTH_M, _arrow, move_markers
from app.web.snapshot import Snapshot
from app.web.view import ShadowSwitch
from paths import Path

CAMERA_POSITION = (1.05, -0.55, 0.75)  # as app.web.server [m]
CAMERA_LOOK_AT = (0.2, 0.4, 0.2)


class RobotScene:
    """One page's robot, path, r_d, TNB frame and force arrows; ``put`` given: its gizmo."""

    def __init__(
        self, client: viser.ClientHandle, model: mujoco.MjModel, put: Callable | None
    ) -> None:
        self.client = client
        scene = client.scene
        self.robot = RobotView(scene, model)
        scene.configure_environment_map(None)  # the HDRI is slow in software WebGL
        self.rd = scene.add_icosphere("/rd", radius=0.008, color=(255, 80, 40))
        self.tnb = scene.add_frame("/tnb", axes_length=TNB_LENGTH_M, axes_radius=0.003)
        z = np.zeros(3)
        self.forces = scene.add_arrows(
            "/forces",
            np.stack([_arrow(z, z), _arrow(z, z)]).astype(np.float32),
            np.array([(240, 200, 20), (230, 40, 200)], np.uint8),
            shaft_radius=0.004,
            head_radius=0.010,
            head_length=0.02,
        )
        self.path_nodes: list[Any] = []
        self._path_key: Any = None
        self._drawn: Snapshot | None = None
        self.put = put
        self.gizmo: ClientGizmo | None = None
        client.camera.position = CAMERA_POSITION
        client.camera.look_at = CAMERA_LOOK_AT
        client.camera.up_direction = (0.0, 0.0, 1.0)

    def set_path(self, key: Any, path: Path) -> None:
        """Draw ``path`` unless the path of ``key`` (session, version) is already drawn."""
        if key == self._path_key:
            return
        self._path_key = key
        for node in self.path_nodes:
            node.remove()
        pts = np.array([path.position(s) for s in np.linspace(0.0, 1.0, PATH_SAMPLES)])
        scene = self.client.scene
        self.path_nodes = [
            scene.add_point_cloud(
                "/path/line", pts.astype(np.float32), (90, 140, 255), point_size=0.003
            ),
            scene.add_icosphere("/path/start", radius=0.012, color=(40, 200, 70), position=pts[0]),
            scene.add_icosphere("/path/goal", radius=0.012, color=(220, 40, 40), position=pts[-1]),
        ]

    def set_pushable(self, on: bool, tcp: np.ndarray) -> None:
        """The gizmo only on a page that shows its own robot."""
        if on and self.gizmo is None and self.put is not None:
            self.gizmo = ClientGizmo(self.client, tcp, self.put)
        elif not on and self.gizmo is not None:
            self._drawn = None
            if self.gizmo.dragging and self.put is not None:
                self.put(cmd.HandRelease(self.client.client_id))
            self.gizmo.handle.remove()
            self.gizmo = None

    def update(self, snap: Snapshot, path: tuple[Any, Path] | None) -> None:
        """Draw ``snap``; nothing to send when it is the snapshot already drawn (a paused
        or unwatched robot costs no drawing either)."""
        if snap is self._drawn and (path is None or path[0] == self._path_key):
            return
        self._drawn = snap
        with self.client.atomic():
            if path is not None:
                self.set_path(*path)
            if len(snap.body_xpos):
                self.robot.update(snap.body_xpos, snap.body_xmat)
            move_markers(self.rd, self.tnb, self.forces, snap)
            if self.gizmo is not None:
                self.gizmo.update(snap)


def status_line(name: str, snap: Snapshot | None, extra: str = "") -> str:
    if snap is None:
        return f"**{name}** · starting…"
    state = "▶" if snap.playing else "⏸"
    return (
        f"**{name}** {state} · s = {snap.s:.3f} · {snap.mode} · v = {snap.v * 1e3:.0f} mm/s"
        f" · RMSE {snap.rmse_mm:.2f} mm{extra}"
    )


class StudentPanel:
    """A student's controls; every click goes through ``put`` (checked by the server)."""

    def __init__(
        self,
        client: viser.ClientHandle,
        put: Callable[[Any], None],
        name: str = "session",
        shadows: bool = True,
    ) -> None:
        from app.classroom.recording import StudentRecording

        gui = client.gui
        self.client = client
        self.status = gui.add_markdown("")
        self.message = gui.add_markdown("")
        with gui.add_folder("Simulation"):
            for label, make in (
                ("Play", cmd.Play),
                ("Pause", cmd.Pause),
                ("Reset to path start", cmd.Reset),
            ):
                gui.add_button(label).on_click(self._click(put, make))
        self.locked_widgets: list[Any] = []
        with gui.add_folder("Assistance"):
            for preset in PRESETS:
                b = gui.add_button(f"Preset {preset}")
                b.on_click(self._preset(put, preset))
                self.locked_widgets.append(b)
            self.f_v: Any = gui.add_number("f_v [N]", initial_value=40.0, step=1.0)
            self.f_th: Any = gui.add_number("f_th [N]", initial_value=1.2, step=0.1)
            for key, h in (("admittance.f_v", self.f_v), ("admittance.f_th", self.f_th)):
                self.locked_widgets.append(h)

                def changed(e: viser.GuiEvent, key: str = key, h: Any = h) -> None:
                    if e.client is not None:
                        put(cmd.SetSettings({key: h.value}, e.client_id))

                h.on_update(changed)
        self.recording = StudentRecording(gui, put, name)
        with gui.add_folder("View"):
            self.shadows = ShadowSwitch(gui, client.scene, shadows)
        self._locked: bool | None = None

    def say_recording(self, text: str) -> None:
        self.recording.controls.say(text)

    @staticmethod
    def _click(put: Callable[[Any], None], make: Any) -> Callable[[Any], None]:
        return lambda e: put(make(e.client_id))

    @staticmethod
    def _preset(put: Callable[[Any], None], name: str) -> Callable[[Any], None]:
        return lambda e: put(cmd.SetSettings(dict(PRESETS[name]), e.client_id))

    def set_locked(self, locked: bool) -> None:
        if locked == self._locked:
            return
        self._locked = locked
        for h in self.locked_widgets:
            h.disabled = locked
        self.message.content = "🔒 The teacher has locked the settings: push and reset only." * (
            locked
        )

    def show_settings(self, settings: dict[str, Any]) -> None:
        self.recording.show(settings)
        if "admittance.f_v" in settings:
            self.f_v.value = settings["admittance.f_v"]
            self.f_th.value = settings["admittance.f_th"]
