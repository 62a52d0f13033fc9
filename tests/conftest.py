"""Shared fixtures: the robot models are built once per test session."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from assets import MODEL_XML, SCENE_XML
from controllers import NominalModel


@pytest.fixture(scope="session")
def mj_model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(SCENE_XML))


@pytest.fixture(scope="session")
def exact_model() -> NominalModel:
    """Pinocchio model with zero mismatch."""
    return NominalModel(MODEL_XML)


@pytest.fixture(scope="session")
def home_q(mj_model: mujoco.MjModel) -> np.ndarray:
    return mj_model.key("home").qpos[:6].copy()
