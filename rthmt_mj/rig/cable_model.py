"""The cable concept (issue 18) put into a rig's MJCF: each coupled axis' mooring drive, its wagon
and its spring taken out, an opposing pair of winches and lines along the axis put in (MuJoCo's
MjSpec), so that ``rig.actuation = "cable"`` works on the dry rig, on the hull in water and on
the 2-DOF rig alike, from the package's own model file (no second copy of the carriage or the
hull).

The lines are straight and along the floater's coupled axis, hooked where the drive's spring
was hooked: each line's length is a fixed combination of the floater's surge, its drum's
angle and (the hull) its pitch, stretch = +-(x + h pitch) - r theta (+ its rest), a MuJoCo
fixed tendon, h the hook's height over the pitch axis; so the line's pull also pitches the
hull as the spring did. The line stays horizontal [assumption: to first order in the angles,
its heave and the hook's vertical motion do not change its length].
The numbers here are placeholders that rthmt_mj/rig/concepts.py CableRig sets from the
actuation.* keys (drum inertia and radius, line stiffness and damping, pretension, torque
limit); the drums' positions are only drawn.
"""
from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np

WINCH_X_M = 1.6  # the winches stand beyond the rail's ends (drawn only)
PLACEHOLDER_RADIUS_M = 0.025


def _owner(spec, joint: str):
    for body in spec.bodies:
        if any(j.name == joint for j in body.joints):
            return body
    raise KeyError(joint)


def _hook_terms(m: mujoco.MjModel, floater_joint: str, drive_joint: str,
                drive_spring: str) -> list[tuple[str, float]]:
    """(hinge joint, d x_hook / d angle) of the floater's hinges: the line is hooked where the
    drive's spring was (its site on the floater), so a pitch of the hull moves the hook along
    the line by its height times the angle, and the line's pull gives the pitch moment."""
    axis = int(np.argmax(np.abs(m.jnt_axis[m.joint(floater_joint).id])))
    floater = int(m.jnt_bodyid[m.joint(floater_joint).id])
    drive_body = int(m.jnt_bodyid[m.joint(drive_joint).id])
    ten = m.tendon(drive_spring).id
    sites = [int(m.wrap_objid[w]) for w in range(m.tendon_adr[ten],
                                                 m.tendon_adr[ten] + m.tendon_num[ten])
             if m.wrap_type[w] == mujoco.mjtWrap.mjWRAP_SITE]
    hook = [i for i in sites if m.site_bodyid[i] != drive_body]
    if len(hook) != 1 or m.site_bodyid[hook[0]] != floater:
        return []  # the spring hooks to something else (a yoke): no rotation term
    out = []
    for j in range(m.njnt):
        if m.jnt_bodyid[j] == floater and m.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE:
            r = m.site_pos[hook[0]] - m.jnt_pos[j]
            out.append((m.joint(j).name, float(np.cross(m.jnt_axis[j], r)[axis])))
    return out


def _axis_of(m: mujoco.MjModel, joint: str) -> np.ndarray:
    axis = np.zeros(3)
    axis[int(np.argmax(np.abs(m.jnt_axis[m.joint(joint).id])))] = 1.0
    return axis


def cable_model(xml_path: Path, edits: tuple) -> mujoco.MjModel:
    """``xml_path``'s model with, per edit (floater joint, drive joint, drive actuator, drive
    spring, (left winch, right winch)), the drive of ``drive joint`` (its body, actuator,
    spring and their sensors) replaced by the winch pair along the floater joint's axis: per
    winch NAME (the 1-DOF rig's winch_left, winch_right) the joint NAME_drum, the actuators
    NAME_motor and cable_SIDE_line and the tendon cable_SIDE (NAME = winch_SIDE), the left
    winch on the axis' negative side."""
    spec = mujoco.MjSpec.from_file(str(xml_path))
    base = spec.compile()
    keys = {}
    for k in range(base.nkey):
        keys[base.key(k).name] = {base.joint(j).name: base.key_qpos[k, base.jnt_qposadr[j]]
                                  for j in range(base.njnt)
                                  if base.jnt_type[j] in (mujoco.mjtJoint.mjJNT_SLIDE,
                                                          mujoco.mjtJoint.mjJNT_HINGE)}
    sides = []
    for floater_joint, drive_joint, drive_actuator, drive_spring, winches in edits:
        pitch = _hook_terms(base, floater_joint, drive_joint, drive_spring)
        along = _axis_of(base, floater_joint)
        across = np.cross([0.0, 0.0, 1.0], along)  # the drum's axle, horizontal
        for sensor in list(spec.sensors):
            if sensor.objname in (drive_joint, drive_spring):
                spec.delete(sensor)
        spec.delete(spec.actuator(drive_actuator))
        spec.delete(spec.tendon(drive_spring))
        spec.delete(_owner(spec, drive_joint))
        z = 0.1
        for winch, sign in zip(winches, (-1.0, 1.0)):
            side = winch.removeprefix("winch_")
            sides.append(side)
            body = spec.worldbody.add_body(name=winch,
                                           pos=list(sign * WINCH_X_M * along + [0.0, 0.0, z]),
                                           mass=1.0, ipos=[0.0, 0.0, 0.0],
                                           inertia=[1e-6, 1e-6, 1e-6],
                                           explicitinertial=True)
            body.add_joint(name=f"{winch}_drum", type=mujoco.mjtJoint.mjJNT_HINGE,
                           axis=list(across),
                           armature=2.3e-4, damping=0.0)
            body.add_geom(name=f"{winch}_drum", type=mujoco.mjtGeom.mjGEOM_CYLINDER,
                          size=[PLACEHOLDER_RADIUS_M, 0.02, 0],
                          euler=[1.5708, 0, 0] if along[0] else [0, 1.5708, 0],
                          rgba=[0.2, 0.2, 0.7, 1], contype=0, conaffinity=0, group=1)
            ten = spec.add_tendon(name=f"cable_{side}")
            ten.wrap_joint(floater_joint, -sign)  # the left line lengthens as the floater moves +
            ten.wrap_joint(f"{winch}_drum", -PLACEHOLDER_RADIUS_M)
            for joint, coef in pitch:  # the hook's own motion with the floater's rotation
                ten.wrap_joint(joint, -sign * coef)
    for side in sides:
        # the line's elastic force, k (L0 - L) - c dL/dt, only pulling: MuJoCo's forcerange
        spec.add_actuator(name=f"cable_{side}_line", target=f"cable_{side}",
                          trntype=mujoco.mjtTrn.mjTRN_TENDON, gaintype=mujoco.mjtGain.mjGAIN_FIXED,
                          biastype=mujoco.mjtBias.mjBIAS_AFFINE, gainprm=[0] * 10,
                          biasprm=[0] * 10, forcelimited=True, forcerange=[-1000.0, 0.0])
    for side in sides:
        # the winch's servo motor: torque = kv (rate set point - drum rate), WinchDrive's
        spec.add_actuator(name=f"winch_{side}_motor", target=f"winch_{side}_drum",
                          trntype=mujoco.mjtTrn.mjTRN_JOINT, gaintype=mujoco.mjtGain.mjGAIN_FIXED,
                          biastype=mujoco.mjtBias.mjBIAS_AFFINE, gainprm=[0] * 10,
                          biasprm=[0] * 10, forcelimited=True, forcerange=[-1.4, 1.4])
    # the keyframes keep their joints' values; the drums start at zero
    for key in list(spec.keys):
        name = key.name
        spec.delete(key)
        spec.add_key(name=name)
    model = spec.compile()
    for k in range(model.nkey):
        old = keys.get(model.key(k).name, {})
        for j in range(model.njnt):
            if model.joint(j).name in old:
                model.key_qpos[k, model.jnt_qposadr[j]] = old[model.joint(j).name]
    return model
