"""Tool-down inverse kinematics and reachability check of the RA605-710 model.

Closed-form IK for a tool pointing straight down (tool z = -world z) with
q4 = q6 = 0: joint 1 turns the arm plane towards the target, joints 2/3 place
the wrist centre (planar 2-link problem with the 0.040 m elbow offset) and
q5 = 90 deg - q2 - q3 keeps the tool vertical.  Every solution is checked by
MuJoCo forward kinematics on the model itself.

``python assets/ra605/reach.py`` prints the ``home`` keyframe and the joint
ranges / margins along the paper's line and helix.
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

HERE = Path(__file__).resolve().parent
MODEL_XML = HERE / "ra605.xml"

# TCP target of the home keyframe (m): 0.10 m above the start A of the line
HOME_TCP = np.array([0.34, 0.45, 0.25])
MARGIN_DEG = 15.0


class ToolDownIK:
    """Analytic tool-down IK, parameters read from the compiled model."""

    def __init__(self, model: mujoco.MjModel | None = None) -> None:
        self.model = model or mujoco.MjModel.from_xml_path(str(MODEL_XML))
        m = self.model
        self.data = mujoco.MjData(m)
        bp = {n: m.body(n).pos.copy() for n in ("link2", "link3", "link4", "link5")}
        self.a1, self.d1 = bp["link2"][0], bp["link2"][2]  # shoulder (radial, z)
        self.l1 = bp["link3"][2]  # upper arm
        self.fx = bp["link4"][0] + bp["link5"][0]  # forearm along x (0.338)
        self.fz = bp["link4"][2]  # elbow offset (0.040)
        self.l2 = float(np.hypot(self.fx, self.fz))
        self.beta = float(np.arctan2(self.fz, self.fx))
        # wrist centre -> TCP distance, measured with FK at q = 0
        mujoco.mj_kinematics(m, self.data)
        self.tool_len = float(self.data.site("tcp").xpos[0] - self.data.body("link5").xpos[0])
        # q3 at which upper arm and forearm are aligned (stretched / folded)
        self.q3_straight = self.beta - np.pi / 2
        self.q3_folded = self.beta + np.pi / 2

    def solve(self, p_tcp) -> np.ndarray:
        """Joint angles (rad) putting the TCP at p_tcp with the tool down (elbow up)."""
        px, py, pz = p_tcp
        q1 = np.arctan2(py, px)
        du = np.hypot(px, py) - self.a1
        dw = pz + self.tool_len - self.d1
        r2 = du * du + dw * dw
        c = (r2 - self.l1**2 - self.l2**2) / (2 * self.l1 * self.l2)
        if abs(c) > 1:
            raise ValueError(f"target {p_tcp} out of reach")
        th_e = -np.arccos(c)  # elbow up: forearm turned down from the upper arm
        alpha = np.arctan2(dw, du) - np.arctan2(
            self.l2 * np.sin(th_e), self.l1 + self.l2 * np.cos(th_e)
        )
        q2 = np.pi / 2 - alpha
        q3 = self.beta - np.pi / 2 - th_e
        q5 = np.pi / 2 - q2 - q3
        return np.array([q1, q2, q3, 0.0, q5, 0.0])

    def fk(self, q) -> tuple[np.ndarray, np.ndarray]:
        """TCP position and tool z axis (world) from MuJoCo."""
        self.data.qpos[:] = q
        mujoco.mj_kinematics(self.model, self.data)
        return self.data.site("tcp").xpos.copy(), self.data.site("tcp").xmat.reshape(3, 3)[
            :, 2
        ].copy()


def line_path(n: int = 50) -> np.ndarray:
    """The paper's line A -> B."""
    a, b = np.array([0.34, 0.45, 0.15]), np.array([0.0, 0.6, 0.15])
    return a + np.linspace(0.0, 1.0, n)[:, None] * (b - a)


def helix_path(n: int = 50) -> np.ndarray:
    """Helix centred (0.24, 0.45, 0.15), R = 0.1, 2 turns, 0.05 m rise per turn."""
    t = np.linspace(0.0, 2.0, n)  # turns
    ang = 2 * np.pi * t
    return np.stack([0.24 + 0.1 * np.cos(ang), 0.45 + 0.1 * np.sin(ang), 0.15 + 0.05 * t], axis=1)


def check_path(ik: ToolDownIK, points: np.ndarray) -> dict[str, object]:
    """IK on every point, FK check, joint ranges and margins (deg)."""
    qs = np.array([ik.solve(p) for p in points])
    pos_err, ang_err = 0.0, 0.0
    for p, q in zip(points, qs, strict=True):
        x, z = ik.fk(q)
        pos_err = max(pos_err, float(np.linalg.norm(x - p)))
        ang_err = max(ang_err, float(np.arccos(np.clip(-z[2], -1.0, 1.0))))
    rng = np.degrees(ik.model.jnt_range)
    qd = np.degrees(qs)
    limit_margin = np.minimum(qd - rng[:, 0], rng[:, 1] - qd).min(axis=0)
    elbow_margin = np.degrees(
        np.minimum(np.abs(qs[:, 2] - ik.q3_straight), np.abs(qs[:, 2] - ik.q3_folded))
    ).min()
    return {
        "q": qs,
        "qmin_deg": qd.min(axis=0),
        "qmax_deg": qd.max(axis=0),
        "limit_margin_deg": limit_margin,
        "elbow_margin_deg": float(elbow_margin),
        "min_abs_q5_deg": float(np.abs(qd[:, 4]).min()),
        "max_pos_err": pos_err,
        "max_tilt_rad": ang_err,
    }


def home_qpos(ik: ToolDownIK | None = None, decimals: int = 6) -> np.ndarray:
    """Rounded home keyframe; q5 recomputed so q2 + q3 + q5 = 90 deg exactly."""
    ik = ik or ToolDownIK()
    q = np.round(ik.solve(HOME_TCP), decimals)
    q[4] = np.pi / 2 - q[1] - q[2]
    return q


def main() -> None:
    ik = ToolDownIK()
    np.set_printoptions(precision=2, suppress=True)
    print(
        f"wrist->TCP {ik.tool_len:.4f} m, "
        f"elbow straight at q3 = {np.degrees(ik.q3_straight):.2f} deg"
    )
    q = home_qpos(ik)
    x, z = ik.fk(q)
    print("home qpos:", " ".join(f"{v:.10g}" for v in q), "-> tcp", x, "tool z", z)
    for name, pts in (("line", line_path()), ("helix", helix_path())):
        r = check_path(ik, pts)
        print(
            f"--- {name}: max pos err {r['max_pos_err']:.2e} m, "
            f"max tilt {r['max_tilt_rad']:.2e} rad"
        )
        print("  q min (deg):", r["qmin_deg"])
        print("  q max (deg):", r["qmax_deg"])
        print("  limit margin (deg):", r["limit_margin_deg"])
        print(
            f"  elbow margin {r['elbow_margin_deg']:.1f} deg, "
            f"min |q5| {r['min_abs_q5_deg']:.1f} deg"
        )


if __name__ == "__main__":
    main()
