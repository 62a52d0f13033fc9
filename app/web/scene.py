"""The 3D scene: robot (:class:`~app.web.robot_view.RobotView`), floor, path with start/goal,
r_d, TCP trail, TNB frame and force arrows. Built once; :meth:`SceneView.update` only moves
poses and small arrays."""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np
import viser

from app.web.robot_view import RobotView, wxyz_from_matrix
from app.web.snapshot import History, Snapshot
from paths import Path

FORCE_SCALE_M_PER_N = 0.004  # arrow length per newton: 25 N → 10 cm
TNB_LENGTH_M = 0.08
PATH_SAMPLES = 600

_LIFT = np.array([0.0, 0.0, 0.03])  # label above its marker [m]
_RGB_PATH = (90, 140, 255)
_RGB_TRAIL = (255, 150, 40)
_RGB_FORCE = (240, 200, 20)
_RGB_FTAN = (230, 40, 200)


def move_markers(rd: Any, tnb: Any, forces: Any, snap: Snapshot) -> None:
    """Put r_d and the TNB frame at the snapshot's reference, and the force arrows (the
    sensed push and its tangential part) at its TCP."""
    rd.position = snap.r_d
    tnb.position = snap.r_d
    tnb.wxyz = wxyz_from_matrix(snap.R_tnb)
    f_tan = snap.f_tnb[0] * snap.R_tnb[:, 0]
    forces.points = np.stack(
        [
            _arrow(snap.tcp, snap.f_ext * FORCE_SCALE_M_PER_N),
            _arrow(snap.tcp, f_tan * FORCE_SCALE_M_PER_N),
        ]
    ).astype(np.float32)


def _arrow(start: np.ndarray, vec: np.ndarray) -> np.ndarray:
    """(2, 3) start/end; a zero vector becomes a hair-thin stub (Viser wants a direction)."""
    if float(np.linalg.norm(vec)) < 1e-6:
        vec = np.array([0.0, 0.0, 1e-6])
    return np.stack([start, start + vec])


class SceneView:
    """Owns the global (all-client) scene nodes."""

    def __init__(
        self, server: viser.ViserServer, model: mujoco.MjModel, path: Path, env_map: bool = True
    ) -> None:
        self.server = server
        scene = server.scene
        scene.set_up_direction("+z")
        # a plant with elastic joints has rotor bodies after the arm's: the view draws the
        # bodies of ``model`` only
        self.robot = RobotView(scene, model)
        if not env_map:  # the HDRI costs ~10 s of start-up in software WebGL
            scene.configure_environment_map(None)
            scene.add_light_hemisphere("/light/sky", intensity=1.5)
            scene.add_light_directional("/light/sun", intensity=2.0, position=(1.0, -1.0, 2.0))
        self.path_nodes: list[viser.SceneNodeHandle] = []
        self.set_path(path)
        self.rd = scene.add_icosphere("/rd", radius=0.008, color=(255, 80, 40))
        # Point clouds, not thick lines: Line2 shaders make software WebGL crawl.
        self.trail = scene.add_point_cloud(
            "/trail", np.zeros((1, 3), np.float32), _RGB_TRAIL, point_size=0.0025
        )
        self.tnb = scene.add_frame(
            "/tnb", axes_length=TNB_LENGTH_M, axes_radius=0.003, origin_radius=0.004
        )
        for i, name in enumerate("tnb"):
            pos = np.zeros(3)
            pos[i] = TNB_LENGTH_M * 1.25
            scene.add_label(f"/tnb/{name}", name, position=pos)
        z = np.zeros(3)
        self.forces = scene.add_arrows(
            "/forces",
            np.stack([_arrow(z, z), _arrow(z, z)]).astype(np.float32),
            np.array([_RGB_FORCE, _RGB_FTAN], np.uint8),
            shaft_radius=0.004,
            head_radius=0.010,
            head_length=0.02,
        )
        # Scale bar: a fixed 25 N arrow beside the robot base.
        bar0 = np.array([0.45, -0.25, 0.01])
        scene.add_arrows(
            "/force_scale",
            _arrow(bar0, np.array([25 * FORCE_SCALE_M_PER_N, 0, 0]))[None].astype(np.float32),
            _RGB_FORCE,
            shaft_radius=0.003,
            head_radius=0.008,
            head_length=0.015,
        )
        scene.add_label("/force_scale/label", "25 N", position=bar0 + np.array([0.05, 0.0, 0.03]))
        self._frame = 0

    def set_path(self, path: Path) -> None:
        """Draw ``path`` (polyline) and its start (green) and goal (red) markers."""
        for node in self.path_nodes:
            node.remove()
        scene = self.server.scene
        pts = np.array([path.position(s) for s in np.linspace(0.0, 1.0, PATH_SAMPLES)])
        start, goal = pts[0], pts[-1]
        self.path_nodes = [
            scene.add_point_cloud(
                "/path/line", pts.astype(np.float32), _RGB_PATH, point_size=0.002
            ),
            scene.add_icosphere("/path/start", radius=0.012, color=(40, 200, 70), position=start),
            scene.add_icosphere("/path/goal", radius=0.012, color=(220, 40, 40), position=goal),
            scene.add_label("/path/start_label", "start", position=start + _LIFT),
            scene.add_label("/path/goal_label", "goal", position=goal + _LIFT),
        ]

    def update(self, snap: Snapshot, history: History) -> None:
        """Move the robot, r_d, TNB frame and force arrows; the trail every 3rd call."""
        server = self.server
        with server.atomic():
            if len(snap.body_xpos):
                self.robot.update(snap.body_xpos, snap.body_xmat)
            move_markers(self.rd, self.tnb, self.forces, snap)
            if self._frame % 3 == 0:
                pts = history.trail_points()
                if len(pts):
                    self.trail.points = pts.astype(np.float32)
        self._frame += 1
