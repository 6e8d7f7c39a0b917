"""Every MJCF model loads, steps 1 s with no MuJoCo warning, and names every object
(the generic model test of mujoco_menagerie)."""
from pathlib import Path

import mujoco
import numpy as np
import pytest

MODELS = sorted((Path(__file__).resolve().parents[1] / "rthmt_mj" / "rigs").glob("*/model/*.xml"))
NAMED = [mujoco.mjtObj.mjOBJ_BODY, mujoco.mjtObj.mjOBJ_JOINT, mujoco.mjtObj.mjOBJ_GEOM,
         mujoco.mjtObj.mjOBJ_SITE, mujoco.mjtObj.mjOBJ_TENDON, mujoco.mjtObj.mjOBJ_ACTUATOR,
         mujoco.mjtObj.mjOBJ_SENSOR, mujoco.mjtObj.mjOBJ_LIGHT, mujoco.mjtObj.mjOBJ_KEY]
COUNTS = {mujoco.mjtObj.mjOBJ_BODY: "nbody", mujoco.mjtObj.mjOBJ_JOINT: "njnt",
          mujoco.mjtObj.mjOBJ_GEOM: "ngeom", mujoco.mjtObj.mjOBJ_SITE: "nsite",
          mujoco.mjtObj.mjOBJ_TENDON: "ntendon", mujoco.mjtObj.mjOBJ_ACTUATOR: "nu",
          mujoco.mjtObj.mjOBJ_SENSOR: "nsensordata", mujoco.mjtObj.mjOBJ_LIGHT: "nlight",
          mujoco.mjtObj.mjOBJ_KEY: "nkey"}


def test_there_are_models():
    assert any(p.name == "rig.xml" for p in MODELS)


@pytest.mark.parametrize("path", MODELS, ids=lambda p: p.name)
def test_model_steps_one_second_without_warning(path):
    model = mujoco.MjModel.from_xml_path(str(path))
    data = mujoco.MjData(model)
    if model.nkey:
        mujoco.mj_resetDataKeyframe(model, data, 0)
    steps = int(round(1.0 / model.opt.timestep))
    for _ in range(steps):
        mujoco.mj_step(model, data)
    assert all(w.number == 0 for w in data.warning), [w.number for w in data.warning]
    assert np.isfinite(data.qpos).all()


@pytest.mark.parametrize("path", MODELS, ids=lambda p: p.name)
def test_every_object_is_named(path):
    model = mujoco.MjModel.from_xml_path(str(path))
    n_of = {mujoco.mjtObj.mjOBJ_SENSOR: model.nsensor}
    for obj in NAMED:
        n = n_of.get(obj, getattr(model, COUNTS[obj]))
        for i in range(n):
            if obj == mujoco.mjtObj.mjOBJ_BODY and i == 0:
                continue  # the world body
            assert mujoco.mj_id2name(model, obj, i), f"{path.name}: unnamed {obj.name} #{i}"


@pytest.mark.parametrize("path", MODELS, ids=lambda p: p.name)
def test_every_body_has_explicit_inertia(path):
    text = path.read_text()
    assert text.count("<body ") == text.count("<inertial "), "a body without <inertial>"
