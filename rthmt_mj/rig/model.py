"""The MuJoCo model of the rig: load ``models/rig.xml``, apply a RigConfig, named accessors.

Lookups go by MJCF name, never by raw index, in the manner of dm_control's Physics.
"""
from __future__ import annotations

from pathlib import Path

import mujoco

from ..errors import RthmtError
from .params import RigConfig

MODELS_DIR = Path(__file__).resolve().parents[2] / "models"
RIG_XML = MODELS_DIR / "rig.xml"


class PhysicsWarning(RthmtError):
    """MuJoCo raised a warning (bad qacc, constraint overflow...) during a step."""


# The floater of each model: (body, its surge joint, its friction actuator). The dry rig's
# carriage on the rail, or the hull in the basin (models/hull_in_water.xml).
FLOATERS = (("carriage", "carriage_slide", "carriage_stiction"),
            ("hull", "hull_surge", "hull_stiction"))


class RigModel:
    """MjModel + MjData with accessors in physical terms (model scale). ``water`` and
    ``scales`` are needed for a model with a hull (rthmt_mj.water.hydro)."""

    def __init__(self, config: RigConfig, xml_path: Path | None = None, water=None, scales=None,
                 seed: int = 0):
        self.config = config
        xml_path = MODELS_DIR / config.model if xml_path is None else xml_path
        self.model = mujoco.MjModel.from_xml_path(str(xml_path))
        self.data = mujoco.MjData(self.model)
        m = self.model
        found = [f for f in FLOATERS if mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, f[0]) >= 0]
        if not found:
            raise RthmtError(f"{xml_path}: no floater body ({' or '.join(f[0] for f in FLOATERS)})")
        body, joint, friction = found[0]
        self.floater_body, self.floater_joint = body, joint
        self.JOINTS = ("drive_left_slide", joint, "drive_right_slide")
        jid = {n: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, n) for n in self.JOINTS}
        self.qadr = {n: int(m.jnt_qposadr[i]) for n, i in jid.items()}
        self.dadr = {n: int(m.jnt_dofadr[i]) for n, i in jid.items()}
        self.q_left = self.qadr["drive_left_slide"]
        self.q_carriage = self.qadr[joint]
        self.q_right = self.qadr["drive_right_slide"]
        self.dof_carriage = self.dadr[joint]
        j = jid[joint]
        # the floater's end stoppers' pistons (None: free, the hull in the basin)
        self.floater_stops_m = ((float(m.jnt_range[j, 0] + m.jnt_margin[j]),
                                 float(m.jnt_range[j, 1] - m.jnt_margin[j]))
                                if m.jnt_limited[j] else None)
        self.ten_left = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_TENDON, "spring_left")
        self.ten_right = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_TENDON, "spring_right")
        self.act_left = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, "drive_left_motor")
        self.act_right = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, "drive_right_motor")
        self.act_stiction = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, friction)
        self._apply(config)
        self.hydro = None
        self.q_heave = self.q_pitch = None  # the hull's heave and pitch, if it has them
        if body == "hull":
            from ..water.hydro import Hydrodynamics

            if water is None or scales is None:
                raise RthmtError(f"{xml_path} floats a hull: it needs the water and the scales")
            self.hydro = Hydrodynamics(m, self.data, water, scales, seed)
            self.q_heave, self.q_pitch = self.hydro.qadr[1], self.hydro.qadr[2]
        self._warnings = [self.data.warning[i] for i in range(int(mujoco.mjtWarning.mjNWARNING))]
        mujoco.mj_resetDataKeyframe(m, self.data, 0)
        mujoco.mj_forward(m, self.data)

    def _apply(self, c: RigConfig) -> None:
        m = self.model
        m.opt.timestep = c.physics_step_s
        body = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, self.floater_body)
        scale = c.carriage_mass_kg / m.body_mass[body]
        m.body_mass[body] = c.carriage_mass_kg
        m.body_inertia[body] *= scale
        for name in ("drive_left", "drive_right"):
            b = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name)
            s = c.drive_wagon_mass_kg / m.body_mass[b]
            m.body_mass[b] = c.drive_wagon_mass_kg
            m.body_inertia[b] *= s
            j = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, f"{name}_slide")
            m.dof_frictionloss[m.jnt_dofadr[j]] = c.drive_wagon_friction_n
        # Place the drive wagons so that each spring spans spring_length_home_m at home.
        mujoco.mj_forward(m, self.data)
        for name, ten, sign in (("drive_left", self.ten_left, -1.0),
                                ("drive_right", self.ten_right, 1.0)):
            b = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, name)
            m.body_pos[b, 0] += sign * (c.spring_length_home_m - self.data.ten_length[ten])
        k = c.spring_stiffness_n_per_m if c.springs_attached else 0.0
        for ten in (self.ten_left, self.ten_right):
            m.tendon_stiffness[ten] = k
            m.tendon_lengthspring[ten] = c.spring_length_home_m - c.spring_preelongation_m
        m.dof_frictionloss[self.dof_carriage] = c.friction_kinetic_n
        mujoco.mj_setConst(m, self.data)

    # --- state, model scale -------------------------------------------------------------
    def carriage_position_m(self) -> float:
        return float(self.data.qpos[self.q_carriage])

    def carriage_velocity_m_per_s(self) -> float:
        return float(self.data.qvel[self.dof_carriage])

    def drive_positions_m(self) -> tuple[float, float]:
        return float(self.data.qpos[self.q_left]), float(self.data.qpos[self.q_right])

    def spring_lengths_m(self) -> tuple[float, float]:
        return float(self.data.ten_length[self.ten_left]), float(self.data.ten_length[self.ten_right])

    def set_qpos(self, carriage_m: float, left_m: float = 0.0, right_m: float = 0.0) -> None:
        d = self.data
        d.qpos[self.q_carriage] = carriage_m
        d.qpos[self.q_left] = left_m
        d.qpos[self.q_right] = right_m
        d.qvel[:] = 0.0
        mujoco.mj_forward(self.model, d)

    def step(self, nstep: int) -> None:
        """Advance ``nstep`` physics steps; any MuJoCo warning becomes PhysicsWarning. The
        water's loads are updated before every step."""
        if self.hydro is None:
            mujoco.mj_step(self.model, self.data, nstep)
        else:
            for _ in range(nstep):
                self.hydro.apply()
                mujoco.mj_step(self.model, self.data)
        for i, w in enumerate(self._warnings):
            if w.number:
                name = mujoco.mjtWarning(i).name
                raise PhysicsWarning(f"MuJoCo warning {name} at t={self.data.time:.4f} s")
