"""Tests of the RA605-710 MuJoCo model in assets/ra605."""

from __future__ import annotations

import importlib.util
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import mujoco
import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))  # also works with bare `pytest`
import assets

G = 9.81
ARM_BODIES = ("link1", "link2", "link3", "link4", "link5", "link6", "ft_sensor", "tool")
LIMITS_DEG = [(-165, 165), (-125, 85), (-55, 185), (-190, 190), (-115, 115), (-360, 360)]
TCP_ZERO = np.array([0.030 + 0.100 + 0.238 + 0.0865 + 0.035 + 0.150, 0.0, 0.375 + 0.340 + 0.040])


def _load_script(name: str):
    spec = importlib.util.spec_from_file_location(f"ra605_{name}", assets.RA605_DIR / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod  # dataclasses need the module registered
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_path(str(assets.SCENE_XML))


@pytest.fixture
def data(model) -> mujoco.MjData:
    return mujoco.MjData(model)


def _tool_z(data) -> np.ndarray:
    return data.site(assets.TCP_SITE).xmat.reshape(3, 3)[:, 2].copy()


def _home(model, data) -> None:
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    mujoco.mj_forward(model, data)


def test_paths_and_names(model):
    assert assets.MODEL_XML.is_file() and assets.SCENE_XML.is_file()
    assert assets.MODEL_XML.parent == assets.RA605_DIR
    assert tuple(model.joint(i).name for i in range(model.njnt)) == assets.JOINT_NAMES
    assert [model.actuator(i).name for i in range(model.nu)] == [f"motor{i}" for i in range(1, 7)]
    for site in (assets.TCP_SITE, assets.FT_SITE):
        assert model.site(site).bodyid[0] == model.body(assets.TOOL_BODY).id
    assert model.sensor(assets.FT_FORCE_SENSOR).type[0] == mujoco.mjtSensor.mjSENS_FORCE
    assert model.sensor(assets.FT_TORQUE_SENSOR).type[0] == mujoco.mjtSensor.mjSENS_TORQUE
    assert model.opt.timestep == 0.001
    assert model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST


def test_gravity_compensated_rollout(model, data):
    _home(model, data)
    for _ in range(2000):  # 2 s
        data.ctrl[:] = data.qfrc_bias
        mujoco.mj_step(model, data)
    assert all(w.number == 0 for w in data.warning)
    assert np.all(np.isfinite(data.qpos)) and np.all(np.isfinite(data.qvel))
    np.testing.assert_allclose(data.qpos, model.key("home").qpos, atol=1e-6)


def test_fk_zero_pose_and_wrist_down(model, data):
    mujoco.mj_forward(model, data)
    np.testing.assert_allclose(data.site(assets.TCP_SITE).xpos, TCP_ZERO, atol=1e-9)
    np.testing.assert_allclose(_tool_z(data), [1, 0, 0], atol=1e-12)
    data.qpos[4] = np.pi / 2
    mujoco.mj_forward(model, data)
    np.testing.assert_allclose(_tool_z(data), [0, 0, -1], atol=1e-12)


def test_masses(model):
    masses = {b: model.body(b).mass[0] for b in ARM_BODIES}
    assert all(m > 0 for m in masses.values())
    assert all(model.body_mass[1:] > 0)
    assert 18.0 <= sum(masses.values()) <= 22.0
    assert masses["ft_sensor"] == pytest.approx(0.25, rel=0.05)
    assert masses["tool"] == pytest.approx(0.9, rel=0.05)


def test_geoms_massless_and_classes(model):
    for i in range(model.ngeom):
        g = model.geom(i)
        if g.type[0] == mujoco.mjtGeom.mjGEOM_MESH:
            assert g.contype[0] == 0 and g.conaffinity[0] == 0 and g.group[0] == 2
        elif g.name != "floor":
            assert g.group[0] == 3


def test_inertials_match_generator(model):
    mk = _load_script("make_meshes")
    for body, props in mk.inertials().items():
        b = model.body(body)
        assert b.mass[0] == pytest.approx(props.mass, rel=1e-3)
        np.testing.assert_allclose(b.ipos, props.pos, atol=1e-5)
        rot = np.zeros(9)
        mujoco.mju_quat2Mat(rot, b.iquat)
        rot = rot.reshape(3, 3)
        inertia = rot @ np.diag(b.inertia) @ rot.T
        np.testing.assert_allclose(inertia, props.inertia, rtol=2e-3, atol=2e-6)


def test_joint_ranges(model):
    np.testing.assert_allclose(model.jnt_range, np.radians(LIMITS_DEG), rtol=0, atol=1e-12)
    assert np.all(model.jnt_limited == 1)
    lim = np.array([180, 180, 90, 30, 30, 15], float)
    np.testing.assert_allclose(model.actuator_ctrlrange, np.stack([-lim, lim], axis=1))
    assert np.all(model.actuator_ctrllimited == 1)


def test_home_keyframe(model, data):
    q = model.key("home").qpos
    assert np.all(q >= model.jnt_range[:, 0]) and np.all(q <= model.jnt_range[:, 1])
    _home(model, data)
    angle = np.arccos(np.clip(-_tool_z(data)[2], -1, 1))
    assert angle < 1e-3
    np.testing.assert_allclose(data.site(assets.TCP_SITE).xpos[:2], [0.34, 0.45], atol=1e-3)
    assert 0.15 <= data.site(assets.TCP_SITE).xpos[2] <= 0.25 + 1e-6


@pytest.mark.parametrize("pose", ["zero", "home"])
def test_no_contacts_at_rest(model, data, pose):
    if pose == "home":
        _home(model, data)
    else:
        mujoco.mj_forward(model, data)
    assert data.ncon == 0


def _hold_still(model, data, force_world=None) -> None:
    """qfrc_applied cancelling gravity (and an optional force on the tool COM)."""
    tool = model.body(assets.TOOL_BODY).id
    data.xfrc_applied[:] = 0
    data.qvel[:] = 0
    mujoco.mj_forward(model, data)
    data.qfrc_applied[:] = data.qfrc_bias
    if force_world is not None:
        data.xfrc_applied[tool, :3] = force_world
        qf = np.zeros(model.nv)
        mujoco.mj_applyFT(model, data, force_world, np.zeros(3), data.xipos[tool], tool, qf)
        data.qfrc_applied[:] -= qf
    mujoco.mj_forward(model, data)
    np.testing.assert_allclose(data.qacc, 0, atol=1e-8)


def _ft_world(model, data) -> np.ndarray:
    rot = data.site(assets.FT_SITE).xmat.reshape(3, 3)
    return rot @ data.sensor(assets.FT_FORCE_SENSOR).data


@pytest.mark.parametrize("pose", ["home", "zero"])
def test_ft_sensor(model, data, pose):
    if pose == "home":
        _home(model, data)
    m_tool = model.body(assets.TOOL_BODY).mass[0]
    _hold_still(model, data)
    f0 = data.sensor(assets.FT_FORCE_SENSOR).data.copy()
    assert np.linalg.norm(f0) == pytest.approx(m_tool * G, rel=0.02)
    # sign convention: reading = force exerted ON the tool BY its parent (sensor),
    # expressed in the ft_site frame -> at rest it points up (supports the weight)
    np.testing.assert_allclose(_ft_world(model, data), [0, 0, m_tool * G], atol=1e-6)
    fw0 = _ft_world(model, data)

    f_ext = np.array([10.0, 0.0, 0.0])
    _hold_still(model, data, f_ext)
    f1 = data.sensor(assets.FT_FORCE_SENSOR).data.copy()
    assert np.linalg.norm(f1 - f0) == pytest.approx(10.0, rel=0.02)
    # the sensor must balance the external push: change = -f_ext
    np.testing.assert_allclose(_ft_world(model, data) - fw0, -f_ext, atol=1e-6)


def test_meshes_deterministic_and_small(tmp_path):
    mk = _load_script("make_meshes")
    mk.main(["--out", str(tmp_path)])
    committed = sorted((assets.RA605_DIR / "meshes").glob("*.stl"))
    assert [p.name for p in committed] == sorted(f"{b}.stl" for b in mk.BODIES)
    assert sum(p.stat().st_size for p in committed) < 1.5e6
    for p in committed:
        assert (tmp_path / p.name).read_bytes() == p.read_bytes(), p.name
        assert len(mk.build_mesh(p.stem).faces) < 1000


def test_model_xml_inertials_explicit():
    root = ET.parse(assets.MODEL_XML).getroot()
    assert root.find("compiler").get("inertiafromgeom") == "false"
    for body in root.iter("body"):
        assert body.find("inertial") is not None, body.get("name")
    base = root.find("worldbody").find("body")
    assert base.get("pos") is None and base.get("quat") is None


def test_reachability():
    reach = _load_script("reach")
    ik = reach.ToolDownIK()
    for pts in (reach.line_path(50), reach.helix_path(50)):
        r = reach.check_path(ik, pts)
        assert r["max_pos_err"] < 1e-9 and r["max_tilt_rad"] < 1e-6
        assert np.all(r["limit_margin_deg"] > 15)
        assert r["elbow_margin_deg"] > 15 and r["min_abs_q5_deg"] > 15


def test_pinocchio_agrees():
    pin = pytest.importorskip("pinocchio")
    mj = mujoco.MjModel.from_xml_path(str(assets.MODEL_XML))
    md = mujoco.MjData(mj)
    pm = pin.buildModelFromMJCF(str(assets.MODEL_XML))
    pd = pm.createData()
    q = np.array([0.3, 0.5, -0.4, 0.7, 1.0, 0.2])
    md.qpos[:] = q
    mujoco.mj_forward(mj, md)
    np.testing.assert_allclose(pin.computeGeneralizedGravity(pm, pd, q), md.qfrc_bias, atol=1e-9)
    mfull = np.zeros((6, 6))
    mujoco.mj_fullM(mj, md, mfull)
    mp = pin.crba(pm, pd, q)
    mp = np.triu(mp) + np.triu(mp, 1).T
    np.testing.assert_allclose(mp, mfull, atol=1e-9)
    pin.framesForwardKinematics(pm, pd, q)
    np.testing.assert_allclose(
        pd.oMf[pm.getFrameId(assets.TCP_SITE)].translation,
        md.site(assets.TCP_SITE).xpos,
        atol=1e-12,
    )
