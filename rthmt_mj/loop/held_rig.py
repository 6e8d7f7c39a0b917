"""The rig and its PLC cycled without a FEM: the force command written where the link
writes the FEM's (the package's [[coupled]] from_fem, with [link] fem_time advanced each
cycle), the floater held by a stiff grip or driven on a prescribed path. The package's own
start-up runs as in an RTHMT run (thesis appendix E on the shipped rigs). The actuators'
qualification tests (rthmt_mj/procedures/qualification.py) and the identification of the
actuation's response (rthmt_mj/design/actuation.py) run on it."""
from __future__ import annotations

import dataclasses
import math

import numpy as np

from ..rig.concepts import following, make_rig
from ..rig.package import package_of
from ..rig.springs import axis_force
from ..scaling import check_plc_scales, for_scenario
from .plc_constants import package_constants, write_rig_constants
from .plc_setup import package_plc, start_up


class QualificationRun:
    """The rig and its PLC, cycled with a force command and a grip on the floater."""

    def __init__(self, s):
        # the floater held or moved by the grip, its surge read on the rail: the encoder,
        # never the optical tracker (no frames are streamed to a held rig)
        if s.tracking.sensor != "encoder":
            s = dataclasses.replace(s, tracking=dataclasses.replace(s.tracking, sensor="encoder"))
        self.s = s
        self.scales = for_scenario(s)
        self.package = pkg = package_of(s.rig)
        self.rig = make_rig(s, pkg, s.cycle_s, rng=np.random.default_rng(s.seed),
                            water=s.water, scales=self.scales, seed=s.seed)
        self.plc = package_plc(pkg, s.cycle_s, s.rthmt.plc_sources, s.rthmt.plc_engine)
        self.plc.write(pkg.scales["length"], self.scales.length)
        self.plc.write(pkg.scales["force"], self.scales.force)
        check_plc_scales(self.plc, self.scales, pkg.scales)
        write_rig_constants(self.plc, package_constants(pkg, s))
        self.sequence = start_up(pkg, s)
        p = self.plc
        # the package's link: the FEM's force enters where the link writes it, per DOF
        self.sym_forces = [p.symbol(c.link["from_fem"]) for c in pkg.coupled]
        self.sym_force = self.sym_forces[0]
        self.sym_time = p.symbol(pkg.link["fem_time"])
        self.sym_trip = p.symbol(pkg.link["trip"])
        self.sym_cause = p.symbol(pkg.link["trip_cause"])
        self.sym_env0 = (p.symbol(pkg.link["env_drive_zero"]) if "env_drive_zero" in pkg.link
                         else None)

    def run(self, duration_s: float, command, path=None, dof: int = 0) -> dict:
        """``command(t)``: the force (N, model scale) asked from t along coupled DOF ``dof``
        (the others asked none); ``path(t)``: the floater's prescribed (position, velocity)
        along it from its start (None: held where it stands; every other DOF is held).
        ``surge_m``, ``true_n``, ``measured_n``: along ``dof``."""
        s, rig, plc = self.s, self.rig, self.plc
        q = s.qualification
        mdl = rig.model
        d = mdl.data
        i_l = mdl.i_left
        tgt_l = self.package.drives[i_l].signals["target"] if i_l is not None else None
        # the force on the floater by the package's springs, sides and roles (rig/springs.py)
        axis = axis_force(self.package, mdl.springs, self.package.coupled[dof].axis)
        sym_force = self.sym_forces[dof]
        q_dof, v_dof = mdl.q_axis[dof], mdl.dof_axis[dof]
        # the other DOFs held by grips of their own (the first DOF's is the rig's external force)
        others = [(j, mdl.q_axis[j], mdl.dof_axis[j], float(d.qpos[mdl.q_axis[j]]))
                  for j in range(len(mdl.q_axis)) if j != dof]
        rings = tuple(dr.signals.get("ring") for dr in self.package.drives)
        env_i = tuple(i for i, _, k in axis.terms if k)
        # force rings on this axis (a rig without them has no measured force: NaN)
        ringed = any(rings[i] for i, _, _ in axis.terms)
        force_full = self.scales.force ** 3  # the PLC divides by scaleForce^3 [C.1]
        n = int(round(duration_s / s.cycle_s))
        cols = {k: np.empty(n) for k in ("t_s", "command_n", "true_n", "measured_n", "surge_m",
                                          "left_pull_n", "drive_left_set_m", "drive_left_m",
                                          "line_left_n", "line_right_n")}
        cols["drives_m"] = np.empty((n, len(self.package.drives)))  # every drive's position
        lines = getattr(rig, "line_tensions_n", None)  # the cable rig's true line tensions
        bit = s.drive.position_bit_m
        q_l = mdl.q_left
        x0 = float(d.qpos[q_dof])
        run_s = None
        trip = None
        for i in range(n):
            t = i * s.cycle_s
            for step in self.sequence.due(t, {"drives_following": following(rig),
                                              "numerical_side_ready": True}):
                for name, value in step.writes.items():
                    plc.write(name, value)
                if step.action == "release":
                    run_s = t
                    self.sequence.mark("let_go", t)  # no hand holds it
            t_run = t - run_s if run_s is not None else -1.0
            f_cmd = command(t_run) if t_run >= 0 else 0.0
            sym_force.set(f_cmd * force_full)
            self.sym_time.set(t)  # a new force every cycle: the watchdog stays quiet
            x, v = float(d.qpos[q_dof]), float(d.qvel[v_dof])
            xp, vp = path(t_run) if (path is not None and t_run >= 0) else (0.0, 0.0)
            grip = (q.hold_stiffness_n_per_m * (x0 + xp - x)
                    + q.hold_damping_n_s_per_m * (vp - v))
            for j, qj, vj, xj in others:
                hold = (q.hold_stiffness_n_per_m * (xj - float(d.qpos[qj]))
                        - q.hold_damping_n_s_per_m * float(d.qvel[vj]))
                if j == 0:
                    rig.external_force_n = hold
                else:
                    d.qfrc_applied[vj] = hold
            if dof == 0:
                rig.external_force_n = grip
            else:
                d.qfrc_applied[v_dof] = grip
            plc.write_inputs(rig.inputs)
            out = plc.scan()
            inp = rig.cycle(out)
            tension = rig.spring_tensions_n
            tl = tension[i_l] if i_l is not None else math.nan
            xs = mdl.drive_positions_m()
            zeros = [0.0] * len(xs)
            for j in env_i:
                zeros[j] = self.sym_env0.get() if self.sym_env0 is not None else 0.0
            cols["t_s"][i] = t_run
            cols["command_n"][i] = f_cmd
            cols["true_n"][i] = axis.of(tension, xs, zeros)
            cols["measured_n"][i] = (axis.of([inp[r] if r else 0.0 for r in rings], xs, zeros)
                                     if ringed else math.nan)
            cols["surge_m"][i] = float(d.qpos[q_dof]) - x0
            cols["drives_m"][i] = xs
            cols["left_pull_n"][i] = tl
            # the mooring drive's set point and position (springs: the thesis' 3 ms lag)
            cols["drive_left_set_m"][i] = out[tgt_l] * bit if tgt_l else math.nan
            cols["drive_left_m"][i] = float(d.qpos[q_l]) if q_l is not None else math.nan
            cols["line_left_n"][i], cols["line_right_n"][i] = (lines() if lines is not None
                                                               else (math.nan, math.nan))
            if trip is None and (self.sym_trip.get() or plc.stopped):
                trip = (t, int(self.sym_cause.get()), plc.fault)
        cols["trip"] = trip
        return cols
