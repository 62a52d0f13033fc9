"""The browser's arm (nested per-body frames) lands where MuJoCo puts each body.

The frames hold poses relative to their parents; composing them down the chain must give
MuJoCo's world poses (``xpos``, ``xmat``) of every body at random joint angles, to 1e-9.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
import viser

from app.web.robot_view import RobotView


def _matrix(wxyz: np.ndarray) -> np.ndarray:
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, np.asarray(wxyz, dtype=float))
    return R.reshape(3, 3)


@pytest.fixture(scope="module")
def server():
    s = viser.ViserServer(port=0, verbose=False)
    yield s
    s.stop()


def test_composed_frames_equal_mujoco_world_poses(server, mj_model) -> None:
    model = mj_model
    view = RobotView(server.scene, model, root="/test_robot")
    data = mujoco.MjData(model)
    rng = np.random.default_rng(0)
    for _ in range(5):
        data.qpos[:] = rng.uniform(model.jnt_range[:, 0], model.jnt_range[:, 1])
        mujoco.mj_kinematics(model, data)
        view.update(data.xpos.copy(), data.xmat.reshape(-1, 3, 3).copy())
        for b in range(1, model.nbody):
            p, R = np.zeros(3), np.eye(3)
            chain = []
            c = b
            while c != 0:
                chain.append(c)
                c = int(model.body_parentid[c])
            for c in reversed(chain):
                f = view._frames[c]
                p = p + R @ np.asarray(f.position)
                R = R @ _matrix(f.wxyz)
            np.testing.assert_allclose(p, data.xpos[b], atol=1e-9)
            np.testing.assert_allclose(R, data.xmat[b].reshape(3, 3), atol=1e-9)


def test_a_new_pose_sends_only_orientations(server, mj_model) -> None:
    model = mj_model
    view = RobotView(server.scene, model, root="/test_robot_msgs")
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    x0 = {b: np.asarray(f.position).copy() for b, f in view._frames.items()}
    data.qpos[:] = 0.3
    mujoco.mj_kinematics(model, data)
    view.update(data.xpos.copy(), data.xmat.reshape(-1, 3, 3).copy())
    for b, f in view._frames.items():  # hinges through the body origins: positions stay
        np.testing.assert_allclose(np.asarray(f.position), x0[b], atol=1e-12)
    moved = [b for b in view._moving if view._turn_only[b]]
    assert len(moved) == 6  # the six joints of the arm
