"""The MuJoCo model of the rig: load ``rthmt_mj/rigs/dry/model/rig.xml``, apply a RigConfig, named accessors.

Lookups go by MJCF name, never by raw index, in the manner of dm_control's Physics.
"""
from __future__ import annotations

from pathlib import Path

import mujoco

from ..errors import RthmtError
from .package import RIGS_DIR, package_of
from .params import RigConfig

RIG_XML = RIGS_DIR / "dry" / "model" / "rig.xml"


class PhysicsWarning(RthmtError):
    """MuJoCo raised a warning (bad qacc, constraint overflow...) during a step."""


def configure(m: mujoco.MjModel, d: mujoco.MjData, c: RigConfig, floater: int,
              drives: list[tuple[int, int, int, int, float]], springs=None) -> None:
    """A RigConfig into a loaded rig model (any rig package): physics step, the floater's
    mass (inertia scaled with it), the drive wagons' mass and friction, the drives placed so
    that each spring spans ``spring_length_home_m`` at home, the springs' stiffness and rest
    length. ``floater``: its body id; ``drives``: (drive body id, its joint's dof, its
    spring's tendon id, the axis it moves along, the side it sits on: -1 or +1); ``springs``:
    each drive's Spring (rthmt_mj/rig/springs.py; None: all the scenario's rig.spring_*). A
    slack spring's rest length is the upper end of a dead band from 0 (MuJoCo's two-valued
    springlength): no force below it."""
    from .springs import Spring

    springs = springs or [Spring(c.spring_stiffness_n_per_m, c.spring_preelongation_m, False)
                          for _ in drives]
    m.opt.timestep = c.physics_step_s
    for b, mass in [(floater, c.carriage_mass_kg)] + [(body, c.drive_wagon_mass_kg)
                                                       for body, *_ in drives]:
        m.body_inertia[b] *= mass / m.body_mass[b]
        m.body_mass[b] = mass
    mujoco.mj_forward(m, d)
    for (b, dof, ten, axis, sign), sp in zip(drives, springs):
        m.dof_frictionloss[dof] = c.drive_wagon_friction_n
        m.body_pos[b, axis] += sign * (c.spring_length_home_m - d.ten_length[ten])
        m.tendon_stiffness[ten] = sp.stiffness_n_per_m if c.springs_attached else 0.0
        rest = c.spring_length_home_m - sp.preelongation_m
        m.tendon_lengthspring[ten] = (0.0, rest) if sp.slack else (rest, rest)


def spring_range_warning(c: RigConfig, names, lengths, t_s: float) -> str:
    """The first spring outside its linear range, as the run's warning ("" if none)."""
    if not c.springs_attached:
        return ""
    for name, length in zip(names, lengths):
        if not c.spring_linear_min_m <= length <= c.spring_linear_max_m:
            return f"{name} left its linear range at t={t_s:.3f} s (length {length:.3f} m)"
    return ""


class RigModel:
    """MjModel + MjData of a rig package's MJCF with accessors in physical terms (model
    scale): per drive (package order) and per coupled DOF, and the thesis' 1-DOF names
    (q_carriage, q_left, q_right...: the first coupled DOF and its mooring and environmental
    drives; None where the rig has no such drive). ``water`` and ``scales`` are needed for a
    model with a hull (rthmt_mj.water.hydro)."""

    def __init__(self, config: RigConfig, xml_path: Path | None = None, water=None, scales=None,
                 seed: int = 0, package=None):
        self.config = config
        self.package = pkg = package if package is not None else package_of(config)
        xml_path = pkg.model if xml_path is None else xml_path
        if pkg.cable_edit and xml_path == pkg.model:
            # the cable concept put onto the package: its winch pair in place of the drive
            from .cable_model import cable_model

            self.model = cable_model(xml_path, pkg.cable_edit)
        else:
            self.model = mujoco.MjModel.from_xml_path(str(xml_path))
        self.data = mujoco.MjData(self.model)
        m = self.model

        def named(kind, name, key):
            i = mujoco.mj_name2id(m, kind, name)
            if i < 0:
                raise RthmtError(f"{pkg.source}: key '{key}': no {kind.name[5:].lower()} "
                                 f"{name!r} in {xml_path}")
            return i

        body = pkg.floater
        self.floater_body_id = named(mujoco.mjtObj.mjOBJ_BODY, body, "floater")
        self.floater_body = body
        J, A, T = mujoco.mjtObj.mjOBJ_JOINT, mujoco.mjtObj.mjOBJ_ACTUATOR, mujoco.mjtObj.mjOBJ_TENDON
        axes = [named(J, c.joint, f"coupled[{i}].joint") for i, c in enumerate(pkg.coupled)]
        self.q_axis = [int(m.jnt_qposadr[j]) for j in axes]
        self.dof_axis = [int(m.jnt_dofadr[j]) for j in axes]
        self.act_axis = [named(A, c.stiction, f"coupled[{i}].stiction")
                         for i, c in enumerate(pkg.coupled)]
        joints = [named(J, d.joint, f"drives[{i}].joint") for i, d in enumerate(pkg.drives)]
        self.q_drive = [int(m.jnt_qposadr[j]) for j in joints]
        self.dof_drive = [int(m.jnt_dofadr[j]) for j in joints]
        self.body_drive = [int(m.jnt_bodyid[j]) for j in joints]
        self.act_drive = [named(A, d.actuator, f"drives[{i}].actuator")
                          for i, d in enumerate(pkg.drives)]
        self.ten_drive = [named(T, d.spring, f"drives[{i}].spring")
                          for i, d in enumerate(pkg.drives)]
        self.spring_names = [d.spring for d in pkg.drives]
        # the thesis' names: the first coupled DOF, its mooring (left) and environmental
        # (right) drive
        self.floater_joint = pkg.coupled[0].joint
        self.q_carriage, self.dof_carriage = self.q_axis[0], self.dof_axis[0]
        self.act_stiction = self.act_axis[0]
        axis0 = pkg.coupled[0].axis
        role = {d.role: i for i, d in reversed(list(enumerate(pkg.drives))) if d.axis == axis0}
        self.i_left, self.i_right = role.get("mooring"), role.get("environmental")

        def pick(values, i):
            return values[i] if i is not None else None

        self.q_left, self.q_right = pick(self.q_drive, self.i_left), pick(self.q_drive, self.i_right)
        self.ten_left, self.ten_right = (pick(self.ten_drive, self.i_left),
                                         pick(self.ten_drive, self.i_right))
        self.act_left, self.act_right = (pick(self.act_drive, self.i_left),
                                         pick(self.act_drive, self.i_right))
        names = [d.joint for d in pkg.drives] + [c.joint for c in pkg.coupled]
        self.qadr = dict(zip(names, self.q_drive + self.q_axis))
        self.dadr = dict(zip(names, self.dof_drive + self.dof_axis))
        # the floater's end stoppers' pistons per coupled DOF (None: free, the hull in the
        # basin); floater_stops_m the first's
        self.axis_stops_m = [(float(m.jnt_range[j, 0] + m.jnt_margin[j]),
                              float(m.jnt_range[j, 1] - m.jnt_margin[j]))
                             if m.jnt_limited[j] else None for j in axes]
        self.floater_stops_m = self.axis_stops_m[0]
        self._apply(config)
        self.hydro = None
        self.q_heave = self.q_pitch = None  # the hull's heave and pitch, if it has them
        if pkg.in_water:
            from ..water.hydro import Hydrodynamics

            if water is None or scales is None:
                raise RthmtError(f"{xml_path} floats a hull: it needs the water and the scales")
            self.hydro = Hydrodynamics(m, self.data, water, scales, seed, body=body)
            self.q_heave, self.q_pitch = self.hydro.qadr[1], self.hydro.qadr[2]
        self._warnings = [self.data.warning[i] for i in range(int(mujoco.mjtWarning.mjNWARNING))]
        mujoco.mj_resetDataKeyframe(m, self.data, 0)
        mujoco.mj_forward(m, self.data)

    def _apply(self, c: RigConfig) -> None:
        from .springs import springs_of

        self.springs = springs_of(self.package, c)
        configure(self.model, self.data, c, self.floater_body_id,
                  [(b, dof, ten, d.axis, d.side) for b, dof, ten, d in
                   zip(self.body_drive, self.dof_drive, self.ten_drive, self.package.drives)],
                  self.springs)
        for dof in self.dof_axis:
            self.model.dof_frictionloss[dof] = c.friction_kinetic_n
        mujoco.mj_setConst(self.model, self.data)

    def drawn_bodies(self) -> list[int]:
        """Body ids of the mooring drive, the floater and the environmental drive (the
        floater's where the rig has no such drive), as the viewer draws the 1-DOF rig."""
        f = self.floater_body_id
        return [self.body_drive[self.i_left] if self.i_left is not None else f, f,
                self.body_drive[self.i_right] if self.i_right is not None else f]

    # --- state, model scale -------------------------------------------------------------
    def carriage_position_m(self) -> float:
        return float(self.data.qpos[self.q_carriage])

    def carriage_velocity_m_per_s(self) -> float:
        return float(self.data.qvel[self.dof_carriage])

    def drive_positions_m(self) -> tuple:
        """Every drive's position, in the package's order (the dry rig: left, right)."""
        q = self.data.qpos
        return tuple(float(q[i]) for i in self.q_drive)

    def spring_lengths_m(self) -> tuple:
        length = self.data.ten_length
        return tuple(float(length[t]) for t in self.ten_drive)

    def set_positions(self, axes_m, drives_m) -> None:
        """The coupled DOFs and the drives placed (zero velocity), rig coordinates."""
        d = self.data
        for q, x in zip(self.q_axis, axes_m):
            d.qpos[q] = x
        for q, x in zip(self.q_drive, drives_m):
            d.qpos[q] = x
        d.qvel[:] = 0.0
        mujoco.mj_forward(self.model, d)

    def set_qpos(self, carriage_m: float, left_m: float = 0.0, right_m: float = 0.0) -> None:
        """The 1-DOF rig's carriage and its two drives placed (other drives at home)."""
        drives = [0.0] * len(self.q_drive)
        for i, x in ((self.i_left, left_m), (self.i_right, right_m)):
            if i is not None:
                drives[i] = x
        self.set_positions([carriage_m] + [0.0] * (len(self.q_axis) - 1), drives)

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
