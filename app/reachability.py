"""Can the RA605 follow a path with the tool pointing down? (``guidesim validate-path``)."""

from __future__ import annotations

from functools import lru_cache

import mujoco
import numpy as np

from assets import MODEL_XML, SCENE_XML
from controllers import NominalModel
from controllers.ik import Reachability, check_path_reachable
from paths import Path

N_SAMPLES = 200


@lru_cache(maxsize=1)
def _robot() -> tuple[NominalModel, np.ndarray, np.ndarray]:
    model = NominalModel(MODEL_XML)
    m = mujoco.MjModel.from_xml_path(str(SCENE_XML))
    home = m.key("home").qpos[:6].copy()
    _, R_hold = model.tcp_pose(home)
    return model, home, R_hold


def check_reachable(path: Path, n: int = N_SAMPLES) -> Reachability:
    """IK continuation along ``n`` samples of the path, from the home pose."""
    model, home, R_hold = _robot()
    s = np.linspace(0.0, 1.0, n)
    return check_path_reachable(model, path.positions(s), R_hold, home, s)


def summary_line(path: Path, reach: Reachability) -> str:
    name = f"{path.name!r} " if getattr(path, "name", "") else ""
    head = f"{name}{path.kind}, length {path.length:.4f} m"
    if reach.reachable:
        return (
            f"{head}: reachable with the tool down (min joint-limit margin "
            f"{reach.min_joint_margin_deg:.1f} deg, min singular value "
            f"{reach.min_singular_value:.3f})"
        )
    return f"{head}: NOT reachable: {reach.reason}"
