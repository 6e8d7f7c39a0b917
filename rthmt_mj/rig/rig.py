"""The rig twin of a rig package (rigs/NAME): MuJoCo model + its drives + the floater's
friction per coupled DOF + sensors, one PLC cycle at a time.

The seam to whoever plays the PLC is the process image: a dict of the package's signal
names in (control words and target counts, as %Q*; the dry rig's ``Commands`` too), a
``ProcessImage`` out (status words, counts, force rings, as %I*).
"""
from __future__ import annotations

from dataclasses import dataclass
from math import floor

import numpy as np

from .drive import Drive, wrap_dint
from .friction import Stiction, friction_law
from .model import RigModel, spring_range_warning
from .params import DriveConfig, RigConfig
from .sensors import ForceRing, encoder_of


@dataclass
class Commands:
    """%Q* of the rig's PLC."""
    ctrl_word_left: int = 0
    target_left_counts: int = 0
    ctrl_word_right: int = 0
    target_right_counts: int = 0


class ProcessImage(dict):
    """%I* of the rig's PLC: twin signal name -> value, as the package's [[drives]] and
    [[coupled]] name them (the dry rig's: the names of appendix C). Read as a dict, or as
    attributes (``inp.wStatusWord1``)."""

    def __getattr__(self, name):
        try:
            return self[name]
        except KeyError:
            raise AttributeError(name) from None


class SpringRangeError(Exception):
    pass


def drive_to_actuator(drive: Drive, a: int, dt: float, act, ctrl, gain, bias, forcerange,
                      adr: int | None = None) -> None:
    """One cycle of a drive into its MuJoCo actuator ``a`` (rthmt_mj/rigs/dry/model/rig.xml: the reference
    position as the actuator state, its rate as ctrl, the loop gains as gain and bias).
    ``adr``: the actuator's activation address in ``act`` (``actuator_actadr``; default ``a``,
    which is right only when every actuator before it has one)."""
    limit = drive.force_limit_n
    forcerange[a, 0] = -limit
    forcerange[a, 1] = limit
    ref, rate, K, C = drive.actuator(dt)
    act[a if adr is None else adr] = ref
    ctrl[a] = rate
    gain[a, 0] = K
    bias[a, 1] = -K
    bias[a, 2] = -C


class Rig:
    """The twin of a rig package (rthmt_mj/rig/package.py): its drives, springs, force rings,
    encoders and dry friction per coupled DOF, one PLC cycle at a time. Commands (%Q*) and
    inputs (%I*) are dicts of the package's signal names; the dry rig's Commands works too."""

    def __init__(self, rig: RigConfig, drive: DriveConfig, cycle_s: float = 0.001,
                 rng: np.random.Generator | None = None, water=None, scales=None, seed: int = 0,
                 package=None):
        if abs(cycle_s / rig.physics_step_s - round(cycle_s / rig.physics_step_s)) > 1e-9:
            raise ValueError("the PLC cycle must be an integer multiple of the physics step")
        self.rig_cfg = rig
        self.drive_cfg = drive
        self.cycle_s = cycle_s
        self.nsub = int(round(cycle_s / rig.physics_step_s))
        self.model = mdl = RigModel(rig, water=water, scales=scales, seed=seed, package=package)
        self.package = pkg = mdl.package
        self.rng = rng if rng is not None else np.random.default_rng(0)
        m, d = mdl.model, mdl.data
        self.drives = [Drive(drive, rig.end_switch_m) for _ in pkg.drives]
        self.drive_left = self.drives[mdl.i_left] if mdl.i_left is not None else None
        self.drive_right = self.drives[mdl.i_right] if mdl.i_right is not None else None
        # what moves along each coupled DOF: the floater, and a yoke that follows it there
        self.axis_mass_kg = [rig.carriage_mass_kg + float(m.body_mass[m.body(c.yoke).id])
                             if c.yoke else rig.carriage_mass_kg for c in pkg.coupled]
        self.stictions = [Stiction(m, d, act, dof, rig.friction_static_n, rig.friction_kinetic_n,
                                   rig.stick_velocity_m_per_s, mass, rig.presliding_displacement_m,
                                   law=friction_law(rig))
                          for act, dof, mass in zip(mdl.act_axis, mdl.dof_axis, self.axis_mass_kg)]
        self.stiction = self.stictions[0]
        self.rings = [ForceRing(cycle_s) for _ in pkg.drives]
        self.inputs = ProcessImage()
        self.external_force_n = 0.0  # a hand or tow rope on the carriage (friction tests)
        self.spring_out_of_range = ""  # first excursion out of the linear range, reported
        # Encoders zero where the floater stands at start-up: near the springs' equilibrium,
        # as far off it as friction left it, 1-2 cm from start to start [5.2.13] (on the
        # coupled DOFs whose package says start_scatter, one draw each)
        half = 0.5 * rig.start_position_scatter_m
        self.zero_m = [self.spring_equilibrium_m() + (float(self.rng.uniform(-half, half))
                                                      if half > 0 and c.start_scatter else 0.0)
                       for c in pkg.coupled]
        self.carriage_zero_m = self.zero_m[0]
        mdl.set_positions(self.zero_m, [0.0] * len(pkg.drives))
        self._qpos, self._qvel, self._act_force = d.qpos, d.qvel, d.actuator_force
        self._qfrc_applied = d.qfrc_applied
        self._dof_carriage = mdl.dof_carriage
        self._ten_length = d.ten_length
        self._act, self._ctrl = d.act, d.ctrl
        self._forcerange = m.actuator_forcerange
        self._gain, self._bias = m.actuator_gainprm, m.actuator_biasprm
        self._bit = drive.actual_position_bit_m  # what the drives report [C.6]
        self._vbit = drive.velocity_raw_bit_m_per_s
        # per drive, made once (not per cycle): its command and sensor signals and indices
        sig = [dr.signals for dr in pkg.drives]
        # (its activation's address in data.act: a position drive's actuator integrates its
        # reference, dyntype "integrator"; rig check refuses one without)
        self._drive_cmd = tuple(zip(self.drives, [x["ctrl_word"] for x in sig],
                                    [x["target"] for x in sig], mdl.q_drive, mdl.dof_drive,
                                    mdl.act_drive,
                                    [int(m.actuator_actadr[a]) for a in mdl.act_drive]))
        self._drive_sense = tuple(zip(self.drives, [x["status_word"] for x in sig],
                                      [x["position"] for x in sig], [x["velocity"] for x in sig],
                                      mdl.q_drive, mdl.dof_drive))
        self.status_keys = tuple(x["status_word"] for x in sig)
        self._ten = tuple(mdl.ten_drive)
        # (stiffness, rest length): a slack spring's rest is its dead band's upper end
        self._spring_k = tuple((float(m.tendon_stiffness[t]), float(m.tendon_lengthspring[t, 1]))
                               for t in mdl.ten_drive)
        self._slack = tuple(sp.slack for sp in mdl.springs)
        self._ring_keys = tuple(x["ring"] for x in sig)
        self._encoders = tuple(zip([c.encoder for c in pkg.coupled], mdl.q_axis, self.zero_m,
                                   [encoder_of(c) for c in pkg.coupled]))
        self._axes = tuple(zip(self.stictions, mdl.q_axis, mdl.dof_axis))
        for st, zero in zip(self.stictions, self.zero_m):
            st.stick_at(zero)
        self._update_inputs()

    # ------------------------------------------------------------------------------------
    @property
    def time_s(self) -> float:
        return float(self.model.data.time)

    @property
    def data(self):
        return self.model.data

    def spring_equilibrium_m(self) -> float:
        """Floater position where the springs balance with the drives at home."""
        return 0.0  # alike springs, symmetric geometry (the shipped models)

    def position_m(self) -> tuple:
        """The coupled DOFs' positions (the 2-DOF rig: surge, sway), rig coordinates."""
        q = self._qpos
        return tuple(float(q[i]) for i in self.model.q_axis)

    def velocity_m_per_s(self) -> tuple:
        v = self._qvel
        return tuple(float(v[i]) for i in self.model.dof_axis)

    def drive_positions_m(self) -> tuple:
        return self.model.drive_positions_m()

    def force_on_carriage_n(self) -> np.ndarray:
        """The springs' force on the floater (N) along each coupled DOF, true tensions."""
        out = np.zeros(len(self.package.coupled))
        axes = [c.axis for c in self.package.coupled]
        for dr, tension in zip(self.package.drives, self.spring_tensions_n):
            out[axes.index(dr.axis)] += dr.side * tension
        return out

    def place_carriage(self, position_m: float) -> None:
        """Move the carriage by hand (zero velocity) to ``position_m`` in rig coordinates."""
        drives = self.model.drive_positions_m()
        self.model.set_positions([position_m] + list(self.position_m()[1:]), drives)
        self.stiction.stick_at(position_m)
        self._update_inputs()

    def check_springs_at_start(self) -> None:
        c = self.rig_cfg
        if not c.springs_attached:
            return
        for name, length in zip(self.model.spring_names, self.model.spring_lengths_m()):
            if not c.spring_linear_min_m <= length <= c.spring_linear_max_m:
                raise SpringRangeError(
                    f"{name} starts at {length:.3f} m, outside its linear range "
                    f"{c.spring_linear_min_m}-{c.spring_linear_max_m} m")

    def cycle(self, cmd) -> ProcessImage:
        """Advance one PLC cycle: drives read the control words, physics steps, sensors
        sample. ``cmd``: the %Q* image (signal name -> value), or the dry rig's Commands."""
        if not isinstance(cmd, dict):
            cmd = vars(cmd)
        qp = self._qpos.tolist()  # plain floats: numpy scalars are slow in scalar arithmetic
        qv = self._qvel.tolist()
        self._drive_positions(self._drive_cmd, cmd, qp, qv, self._act_force.tolist())
        return self._step_physics(qp, qv)

    def _drive_positions(self, drives, cmd, qp, qv, force) -> None:
        """The position drives' cascades (rig/drive.py) into their MuJoCo actuators; ``drives``:
        (drive, control-word key, target key, qpos index, dof, actuator) rows."""
        dt = self.cycle_s
        act, ctrl, gain = self._act, self._ctrl, self._gain
        bias, limit = self._bias, self._forcerange
        for drive, k_ctrl, k_target, q, dof, a, adr in drives:
            drive.begin_cycle(cmd[k_ctrl], cmd[k_target], qp[q], qv[dof], force[a], dt)
            drive_to_actuator(drive, a, dt, act, ctrl, gain, bias, limit, adr)

    def _step_physics(self, qp, qv) -> ProcessImage:
        """What ends every rig's cycle (and the actuation concepts', rig/concepts.py): the
        external force, the friction, the physics' sub-steps, the sensors."""
        self._qfrc_applied[self._dof_carriage] = self.external_force_n
        for st, q, dof in self._axes:
            st.update(qp[q], qv[dof])
        self.model.step(self.nsub)
        self._update_inputs()
        return self.inputs

    def _update_inputs(self) -> None:
        qp = self._qpos.tolist()
        qv = self._qvel.tolist()
        bit = self._bit
        vbit = self._vbit
        inp = self.inputs
        for drive, k_status, k_pos, k_vel, q, dof in self._drive_sense:
            inp[k_status] = drive.status_word
            inp[k_pos] = wrap_dint(floor(qp[q] / bit + 0.5))
            if k_vel:
                inp[k_vel] = wrap_dint(floor(qv[dof] / vbit + 0.5))
        for key, q, zero, counts in self._encoders:
            inp[key] = counts(qp[q] - zero)
        length = self._ten_length.tolist()
        lengths = [length[t] for t in self._ten]
        tensions = tuple([k * (x - rest) for x, (k, rest) in zip(lengths, self._spring_k)])
        if True in self._slack:
            tensions = tuple([max(t, 0.0) if sl else t for t, sl in zip(tensions, self._slack)])
        self.spring_tensions_n = tensions  # true tensions, for the recorders
        for key, ring, tension in zip(self._ring_keys, self.rings, tensions):
            if key:
                inp[key] = ring.update(tension)
        if not self.spring_out_of_range:
            self.spring_out_of_range = spring_range_warning(
                self.rig_cfg, self.model.spring_names, lengths, self.model.data.time)
