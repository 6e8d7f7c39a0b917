"""The rig with another mooring actuation (rthmt_mj/rig/actuation.py): the same process-image
seam as ``Rig`` (Commands in, Inputs out, one PLC cycle at a time), the same carriage,
environmental drive and spring; only the mooring side differs.

``spring_tensions_n`` keeps its meaning for the recorders: (the mooring actuation's pull on the
floater towards -x, the environmental spring's tension), so that the loop's achieved force,
``right - k env - left``, is the mooring force on the floater whatever pulls it.
"""
from __future__ import annotations

from math import floor

import mujoco

from .actuation import ActuationConfig, ForceDrive, WinchDrive
from .drive import STATUS_FOLLOWING, wrap_dint
from .rig import ProcessImage, Rig
from .sensors import ForceRing


def _loadcell(act: ActuationConfig, cycle_s: float) -> ForceRing:
    return ForceRing(cycle_s, cutoff_hz=act.loadcell_cutoff_hz, sample_hz=act.loadcell_sample_hz)


class ForceRig(Rig):
    """The mooring drives (the package's drives of model "force", one per coupled axis) in
    torque mode, each joined to the carriage by a stiff load link: its tendon (``spring_left``
    of rthmt_mj/rigs/dry/model/rig.xml) given the link's stiffness and damping, its ring a fast load cell."""

    def __init__(self, rig, drive, act: ActuationConfig, cycle_s: float = 0.001, **kw):
        super().__init__(rig, drive, cycle_s, **kw)
        self.act_cfg = act
        mdl = self.model
        m, d = mdl.model, mdl.data
        self.i_forces = [j for j, dr in enumerate(self.package.drives) if dr.model == "force"]
        self.i_force = self.i_forces[0]
        # each link holds the pull of its axis' other springs (the thesis rig's environmental
        # spring's pre-tension; none on a rig whose only actuator is the forcer) with the
        # carriage where it stands, so that switching on asks for no jump
        k = list(self._spring_k)
        for i in self.i_forces:
            ten = mdl.ten_drive[i]
            m.tendon_stiffness[ten] = act.link_stiffness_n_per_m
            m.tendon_damping[ten] = act.link_damping_n_s_per_m
            m.tendon_lengthspring[ten] = (float(d.ten_length[ten])
                                          - self._held_pull_n(i) / act.link_stiffness_n_per_m)
        mujoco.mj_forward(m, d)  # (no mj_setConst: it would reset the state to qpos0)
        for i in self.i_forces:
            ten = mdl.ten_drive[i]
            k[i] = (act.link_stiffness_n_per_m, float(m.tendon_lengthspring[ten, 0]))
        self._spring_k = tuple(k)
        self.force_drives = [ForceDrive(drive, act, cycle_s) for _ in self.i_forces]
        self.force_drive = self.force_drives[0]
        self._force = []
        for i, fd in zip(self.i_forces, self.force_drives):
            self.rings[i] = _loadcell(act, cycle_s)
            sig = self.package.drives[i].signals
            self._force.append((fd, sig["ctrl_word"], sig["target"], sig["status_word"],
                                mdl.act_drive[i]))
        self._others = tuple(c for j, c in enumerate(self._drive_cmd) if j not in self.i_forces)
        self._update_inputs()

    def _held_pull_n(self, i: int) -> float:
        """The tension force drive ``i``'s link holds at home: what balances the other springs
        on its axis at their pre-elongation (side_i T_i + sum_j side_j k_j e_j = 0)."""
        drives, springs = self.package.drives, self.model.springs
        axis = drives[i].axis
        others = sum(dr.side * sp.stiffness_n_per_m * sp.preelongation_m
                     for j, (dr, sp) in enumerate(zip(drives, springs))
                     if j not in self.i_forces and dr.axis == axis)
        return -others / drives[i].side

    def cycle(self, cmd) -> ProcessImage:
        if not isinstance(cmd, dict):
            cmd = vars(cmd)
        dt = self.cycle_s
        qp = self._qpos.tolist()
        qv = self._qvel.tolist()
        force = self._act_force.tolist()
        act, ctrl, gain = self._act, self._ctrl, self._gain
        bias, limit = self._bias, self._forcerange
        m_actadr = self.model.model.actuator_actadr
        for fd, k_ctrl, k_target, _, a in self._force:
            f = fd.cycle(cmd[k_ctrl], cmd[k_target], dt)
            # the actuator as a pure force: gain and position/velocity bias zero
            gain[a, 0] = 0.0
            bias[a, 0], bias[a, 1], bias[a, 2] = f, 0.0, 0.0
            ctrl[a] = 0.0
            if m_actadr[a] >= 0:  # the thesis' forcer keeps its position drive's integrator
                act[m_actadr[a]] = 0.0
            limit[a, 0], limit[a, 1] = -fd.force_limit_n, fd.force_limit_n
        self._drive_positions(self._others, cmd, qp, qv, force)
        return self._step_physics(qp, qv)

    def _update_inputs(self) -> None:
        super()._update_inputs()
        for fd, _, _, k_status, _ in getattr(self, "_force", ()):
            self.inputs[k_status] = fd.status_word


class CableRig(Rig):
    """An opposing pair of winches and lines per coupled axis (rthmt_mj/rig/cable_model.py; the
    package's drives of model "winch", per axis its -axis then its +axis one) moors the
    carriage; the environmental drives and springs are the thesis'. ``spring_tensions_n`` gives
    each pair's net pull towards -axis on its first winch and 0 on its second (their sum on
    the floater is what ``force_on_carriage_n`` adds); ``line_tensions_n`` a pair's own."""

    def __init__(self, rig, drive, act: ActuationConfig, cycle_s: float = 0.001, **kw):
        super().__init__(rig, drive, cycle_s, **kw)
        self.act_cfg = act
        mdl = self.model
        m, d = mdl.model, mdl.data
        A = mujoco.mjtObj.mjOBJ_ACTUATOR
        drives = self.package.drives
        self.i_winch = [j for j, dr in enumerate(drives) if dr.model == "winch"]
        pairs = [[j for j in self.i_winch if drives[j].axis == c.axis]
                 for c in self.package.coupled]
        if any(len(p) != 2 or drives[p[0]].side > drives[p[1]].side for p in pairs):
            raise ValueError(f"{self.package.source}: a cable rig needs two drives of model "
                             f"\"winch\" per coupled axis (-axis side first), got "
                             f"{[len(p) for p in pairs]}")
        self._pairs = pairs
        self._lines = [mujoco.mj_name2id(m, A, f"{drives[j].spring}_line") for j in self.i_winch]
        self._motors = [mdl.act_drive[j] for j in self.i_winch]
        self._drum_dof = [mdl.dof_drive[j] for j in self.i_winch]
        tendons = [mdl.ten_drive[j] for j in self.i_winch]
        r = act.drum_radius_m
        for dof, ten in zip(self._drum_dof, tendons):
            m.dof_armature[dof] = act.drum_inertia_kg_m2 + act.motor_inertia_kg_m2
            m.dof_frictionloss[dof] = 0.0  # configure() gave it a wagon's rail friction
            m.tendon_stiffness[ten] = 0.0  # the line's elasticity is its actuator below
            jnt = int(m.dof_jntid[dof])
            adr = int(m.tendon_adr[ten])
            for w in range(adr, adr + int(m.tendon_num[ten])):
                if m.wrap_objid[w] == jnt:
                    m.wrap_prm[w] = -r
        for a in self._motors:
            m.actuator_forcerange[a] = (-act.winch_torque_limit_n_m, act.winch_torque_limit_n_m)
        mujoco.mj_forward(m, d)  # the state stays where Rig placed the carriage
        # pretension: both lines at the set points the PLC will ask with the carriage at rest
        net = rig.spring_stiffness_n_per_m * rig.spring_preelongation_m  # the env spring's pull
        k, c = act.cable_stiffness_n_per_m, act.cable_damping_n_s_per_m
        for a, ten, tension in zip(self._lines, tendons,
                                   (act.pretension_n + 0.5 * net,
                                    act.pretension_n - 0.5 * net) * len(pairs)):
            rest = float(d.ten_length[ten]) - tension / k
            self._bias[a, 0], self._bias[a, 1], self._bias[a, 2] = k * rest, -k, -c
        mujoco.mj_forward(m, d)
        self.winches = [WinchDrive(act) for _ in self.i_winch]
        self.cells = [_loadcell(act, cycle_s) for _ in self.i_winch]
        sig = [drives[j].signals for j in self.i_winch]
        self._winch_keys = tuple((x["ctrl_word"], x["target"]) for x in sig)
        self._cell_keys = tuple(f"{drives[j].spring}_n" for j in self.i_winch)
        # per pair: (its first winch's place in i_winch, status word, ring, its index in drives)
        at = {j: n for n, j in enumerate(self.i_winch)}
        self._pair_keys = tuple((at[p[0]], drives[p[0]].signals["status_word"],
                                 drives[p[0]].signals["ring"], p[0]) for p in pairs)
        self._env = tuple(c for j, c in enumerate(self._drive_cmd) if j not in self.i_winch)
        self._env_sense = tuple(c for j, c in enumerate(self._drive_sense)
                                if j not in self.i_winch)
        self._env_rings = tuple((self._ring_keys[j], self.rings[j], self._ten[j], self._spring_k[j])
                                for j in range(len(drives)) if j not in self.i_winch)
        self._update_inputs()

    def line_tensions_n(self, pair: int = 0) -> tuple[float, float]:
        """The lines' true tensions of a pair (N, >= 0: MuJoCo's force range lets a line only
        pull), its -axis line first."""
        f = self._act_force
        n = self._pair_keys[pair][0]
        return -float(f[self._lines[n]]), -float(f[self._lines[n + 1]])

    def _held_pull_n(self, i: int) -> float:
        """The tension force drive ``i``'s link holds at home: what balances the other springs
        on its axis at their pre-elongation (side_i T_i + sum_j side_j k_j e_j = 0)."""
        drives, springs = self.package.drives, self.model.springs
        axis = drives[i].axis
        others = sum(dr.side * sp.stiffness_n_per_m * sp.preelongation_m
                     for j, (dr, sp) in enumerate(zip(drives, springs))
                     if j not in self.i_forces and dr.axis == axis)
        return -others / drives[i].side

    def cycle(self, cmd) -> ProcessImage:
        if not isinstance(cmd, dict):
            cmd = vars(cmd)
        dt = self.cycle_s
        qp = self._qpos.tolist()
        qv = self._qvel.tolist()
        force = self._act_force.tolist()
        ctrl, gain, bias = self._ctrl, self._gain, self._bias
        for winch, a, dof, (kc, kt) in zip(self.winches, self._motors, self._drum_dof,
                                           self._winch_keys):
            g, rate, integral = winch.cycle(cmd[kc], cmd[kt], qv[dof], force[a], dt)
            gain[a, 0] = g
            bias[a, 0], bias[a, 2] = integral, -g
            ctrl[a] = rate
        self._drive_positions(self._env, cmd, qp, qv, force)
        return self._step_physics(qp, qv)

    def _update_inputs(self) -> None:
        if not hasattr(self, "cells"):
            return  # Rig.__init__'s call, before the lines exist
        qp = self._qpos.tolist()
        qv = self._qvel.tolist()
        inp = self.inputs
        w = self.winches
        # each pair reports to the PLC as its mooring drive did: following when both follow
        for n, k_status, _, _ in self._pair_keys:
            inp[k_status] = w[n].status_word & w[n + 1].status_word
        for drive, k_status, k_pos, k_vel, q, dof in self._env_sense:
            inp[k_status] = drive.status_word
            inp[k_pos] = wrap_dint(floor(qp[q] / self._bit + 0.5))
            if k_vel:
                inp[k_vel] = wrap_dint(floor(qv[dof] / self._vbit + 0.5))
        for key, q, zero, counts in self._encoders:
            inp[key] = counts(qp[q] - zero)
        f = self._act_force.tolist()
        cells = self.cells
        tensions = [0.0] * len(self.package.drives)
        for n, _, _, i in self._pair_keys:
            t_l, t_r = -f[self._lines[n]], -f[self._lines[n + 1]]
            inp[self._cell_keys[n]] = cells[n].update(t_l)
            inp[self._cell_keys[n + 1]] = cells[n + 1].update(t_r)
            tensions[i] = t_l - t_r
        length = self._ten_length.tolist()
        for key, ring, ten, (k, rest) in self._env_rings:
            j = self._ten.index(ten)
            tensions[j] = k * (length[ten] - rest)
            if key:
                inp[key] = ring.update(tensions[j])
        self.spring_tensions_n = tuple(tensions)
        # the ring the PLC reads on each mooring side: its pair's measured net pull
        for n, _, k_ring, _ in self._pair_keys:
            if k_ring:
                inp[k_ring] = inp[self._cell_keys[n]] - inp[self._cell_keys[n + 1]]


def make_rig(s, package, cycle_s: float, **kw) -> Rig:
    """The rig of the package's actuation (rig.toml ``actuation``: springs, force, cable), its
    parameters the scenario's actuation.* keys."""
    cls = {"force": ForceRig, "cable": CableRig}.get(package.actuation)
    if cls is None:
        return Rig(s.rig, s.drive, cycle_s, package=package, **kw)
    return cls(s.rig, s.drive, s.actuation, cycle_s, package=package, **kw)


def following(rig) -> bool:
    """Every drive of the rig follows its set point (appendix E's wait before calibrating)."""
    return all(rig.inputs.get(k, 0) & STATUS_FOLLOWING for k in rig.status_keys if k)
