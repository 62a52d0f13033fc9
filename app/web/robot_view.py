"""The arm in a Viser scene as a chain of nested frames, one per MuJoCo body.

Each body's visible geoms (groups 0-2, as MuJoCo's viewer shows them) are merged into one
mesh, built once and placed in its body's frame; each frame sits in its parent's frame. A
hinge whose axis passes through its body's origin (every joint of the RA605 model) changes
only the orientation of its body relative to the parent, so a new pose of the arm is one
small orientation message per moving body and nothing for the welded F/T sensor and tool.

Why not mjviser's ``ViserMujocoScene.update_from_arrays``: it sets a world pose (position and
orientation) on every batched-mesh and site group, ~21 property writes a frame, and a Viser
property write costs ~20-30 µs of Python (cast, compare, message, wake-up). Measured with one
connected websocket client (`scripts/page_update_bench.py`), the whole page update went from
~1.8 ms to the figure that script prints; with 30 student pages at 20 Hz that difference is
most of a core. mjviser's mesh conversion (:func:`mjviser.conversions.merge_geoms`) is still
what builds the meshes, so the arm looks the same.
"""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np
from mjviser.conversions import group_geoms_by_visual_compat, merge_geoms

VISIBLE_GROUPS = (0, 1, 2)  # MuJoCo's default visible geom groups; 3 = collision shapes


def wxyz_from_matrix(R: np.ndarray) -> np.ndarray:
    """Quaternion (w, x, y, z) of a rotation matrix (3, 3)."""
    q = np.zeros(4)
    mujoco.mju_mat2Quat(q, np.ascontiguousarray(R, dtype=float).reshape(9))
    return q


class RobotView:
    """Bodies ``1..nbody-1`` of ``model`` under ``root`` in ``scene`` (a server's or a
    client's :class:`viser.SceneApi`); :meth:`update` moves them to a snapshot's poses."""

    def __init__(self, scene: Any, model: mujoco.MjModel, root: str = "/robot") -> None:
        self.nbody = int(model.nbody)
        data = mujoco.MjData(model)
        mujoco.mj_kinematics(model, data)
        paths = {0: root}
        self._frames: dict[int, Any] = {}
        self._parent = np.asarray(model.body_parentid).copy()
        # A body moves against its parent when a joint connects them; a hinge through the
        # body origin only turns it (its position in the parent frame stays).
        self._moving = [b for b in range(1, self.nbody) if model.body_jntnum[b] > 0]
        self._turn_only = {
            b: all(
                model.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE and not model.jnt_pos[j].any()
                for j in range(model.body_jntadr[b], model.body_jntadr[b] + model.body_jntnum[b])
            )
            for b in self._moving
        }
        geoms: dict[int, list[int]] = {}
        for g in range(model.ngeom):
            if model.geom_group[g] not in VISIBLE_GROUPS or model.geom_rgba[g, 3] == 0:
                continue
            b = int(model.geom_bodyid[g])
            if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_PLANE:
                scene.add_grid(  # the floor, as mjviser draws it
                    f"{root}/floor{g}",
                    infinite_grid=True,
                    fade_distance=50.0,
                    shadow_opacity=0.2,
                    plane_opacity=0.4,
                    position=data.geom_xpos[g],
                    wxyz=wxyz_from_matrix(data.geom_xmat[g].reshape(3, 3)),
                )
            elif b > 0:
                geoms.setdefault(b, []).append(g)
        for b in range(1, self.nbody):
            p = int(self._parent[b])
            paths[b] = f"{paths[p]}/{mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, b) or b}"
            pos, R = self._relative(data.xpos, data.xmat.reshape(-1, 3, 3), b)
            self._frames[b] = scene.add_frame(
                paths[b], show_axes=False, position=pos, wxyz=wxyz_from_matrix(R)
            )
            for k, ids in enumerate(group_geoms_by_visual_compat(model, geoms.get(b, []))):
                scene.add_mesh_trimesh(f"{paths[b]}/visual{k}", merge_geoms(model, ids))

    def _relative(self, xpos: np.ndarray, xmat: np.ndarray, b: int) -> tuple[Any, Any]:
        """Pose of body ``b`` in its parent's frame: (position [m], rotation (3, 3))."""
        p = int(self._parent[b])
        Rp = xmat[p].reshape(3, 3)
        return Rp.T @ (xpos[b] - xpos[p]), Rp.T @ xmat[b].reshape(3, 3)

    def update(self, body_xpos: np.ndarray, body_xmat: np.ndarray) -> None:
        """World poses of the bodies (nbody, 3) [m] and (nbody, 3, 3); rows past this
        model's bodies (e.g. a plant's motor rotors) are ignored."""
        for b in self._moving:
            pos, R = self._relative(body_xpos, body_xmat, b)
            frame = self._frames[b]
            if not self._turn_only[b]:
                frame.position = pos
            frame.wxyz = wxyz_from_matrix(R)  # Viser sends nothing when it has not changed
