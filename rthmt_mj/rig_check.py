"""``rthmt rig check DIR``: is a rig package (rthmt_mj/rig/package.py) one the loop can run?

Loads the MJCF and finds every name the package gives it; compiles the PLC; checks that every
name in the I/O map exists on both sides (the PLC variable, AT %I* or %Q* as its side says,
and the twin's signal) with compatible types (counts and status words an integer, force
rings and link quantities a REAL), that the coupled DOFs' and the link's symbols, the
start-up's and the constants' exist; then runs the rig and its PLC for one second with the
drives off. Every problem is one line naming the file and the key; none means the package
passes.
"""
from __future__ import annotations

import math
import sys

from .errors import RthmtError
from .rig.package import load_package

# the twin's signals by kind: what the rig produces (%I*) and consumes (%Q*); 'int' wants an
# integer PLC type (counts, status and control words), 'real' a REAL/LREAL (newtons, mm)
DRIVE_IN = {"status_word": "int", "position": "int", "velocity": "int", "ring": "real"}
DRIVE_OUT = {"ctrl_word": "int", "target": "int"}
# the optical tracker's frame over EtherCAT (rthmt_mj/rig/optical.py process_image)
TRACKER_IN = {"qtm_frame": "int", "qtm_x_mm": "real", "qtm_y_mm": "real", "qtm_z_mm": "real",
              "qtm_roll_deg": "real", "qtm_pitch_deg": "real", "qtm_yaw_deg": "real",
              "qtm_residual_mm": "real"}
LINK_KINDS = {"fem_time": "real", "fault": "bool", "trip": "bool", "trip_cause": "int",
              "wave_series": "real", "env_drive_zero": "real", "to_fem": "real",
              "from_fem": "real", "position": "real", "command": "real",
              "clock": "real", "run_ended": "bool"}  # the ADS bridge's (bridge/symbols.py)


def _kind(t) -> str:
    kind = getattr(t, "kind", None)
    if kind == "bool":
        return "bool"
    if kind in ("int", "bits"):
        return "int"
    if kind == "real":
        return "real"
    return str(kind)


def _wants(kind: str) -> str:
    return {"int": "an integer type (counts, a status or control word)",
            "real": "REAL or LREAL", "bool": "BOOL"}[kind]


def twin_signals(package) -> tuple[dict, dict]:
    """The signals the twin produces (%I* side) and consumes (%Q* side): name -> kind."""
    produced, consumed = dict(TRACKER_IN), {}
    for d in package.drives:
        for role, kind in DRIVE_IN.items():
            if d.signals.get(role):
                produced[d.signals[role]] = kind
        for role, kind in DRIVE_OUT.items():
            consumed[d.signals[role]] = kind
    for c in package.coupled:
        produced[c.encoder] = "int"
    if package.actuation == "cable":  # the lines' own load cells (rthmt_mj/rig/concepts.py)
        produced.update({f"{d.spring}_n": "real" for d in package.drives if d.model == "winch"})
    return produced, consumed


class Checker:
    def __init__(self, package):
        self.p = package
        self.problems: list[str] = []

    def problem(self, key: str, text: str, source: str | None = None) -> None:
        self.problems.append(f"{source or self.p.source}: key '{key}': {text}")

    # ------------------------------------------------------------------ MJCF
    def model(self):
        import mujoco

        p = self.p
        try:
            if p.cable_edit:  # the cable concept's winch pair in place of the drive
                from .rig.cable_model import cable_model

                m = cable_model(p.model, p.cable_edit)
            else:
                m = mujoco.MjModel.from_xml_path(str(p.model))
        except Exception as exc:  # MuJoCo's XML errors: one line
            self.problem("model", f"MuJoCo cannot load {p.model}: {' '.join(str(exc).split())}")
            return None
        obj = mujoco.mjtObj

        def need(kind, name, key, what, joint_type=None):
            i = mujoco.mj_name2id(m, kind, name)
            if i < 0:
                self.problem(key, f"no {what} {name!r} in {p.model.name}")
            elif joint_type is not None and m.jnt_type[i] != joint_type:
                self.problem(key, f"joint {name!r} is not a slide joint")
            return i

        need(obj.mjOBJ_BODY, p.floater, "floater", "body")
        slide = mujoco.mjtJoint.mjJNT_SLIDE
        for i, c in enumerate(p.coupled):
            need(obj.mjOBJ_JOINT, c.joint, f"coupled[{i}].joint", "joint", slide)
            need(obj.mjOBJ_ACTUATOR, c.stiction, f"coupled[{i}].stiction", "actuator")
            if c.yoke:
                need(obj.mjOBJ_BODY, c.yoke, f"coupled[{i}].yoke", "body")
        hinge = mujoco.mjtJoint.mjJNT_HINGE
        for i, d in enumerate(p.drives):
            # a winch turns its drum (a hinge); every other drive slides
            if d.model == "winch":
                j = need(obj.mjOBJ_JOINT, d.joint, f"drives[{i}].joint", "joint")
                if j >= 0 and m.jnt_type[j] != hinge:
                    self.problem(f"drives[{i}].joint", f"joint {d.joint!r} is not a hinge (a "
                                 "winch's drum)")
            else:
                need(obj.mjOBJ_JOINT, d.joint, f"drives[{i}].joint", "joint", slide)
            a = need(obj.mjOBJ_ACTUATOR, d.actuator, f"drives[{i}].actuator", "actuator")
            # a position drive's actuator carries its velocity-limited reference as MuJoCo's
            # activation (rthmt_mj/rig/rig.py drive_to_actuator)
            if a >= 0 and d.model == "position" and m.actuator_actadr[a] < 0:
                self.problem(f"drives[{i}].actuator", f"actuator {d.actuator!r} has no "
                             "activation: a position drive's needs dyntype=\"integrator\" "
                             "(its reference is the actuator's state)")
            need(obj.mjOBJ_TENDON, d.spring, f"drives[{i}].spring", "tendon")
        if not self.problems and not p.cable_edit:
            self.sides(m)
        return m

    def sides(self, m) -> None:
        """Each drive's ``side`` is where its spring pulls the floater (the sign of every
        force the twin records and judges, rthmt_mj/rig/springs.py): moving the floater's
        coupled joint towards +axis from the keyframe shortens a spring whose drive sits on
        +axis. A spring that does not change with that joint (hooked to a body that follows
        it through a constraint) is not judged here."""
        import mujoco

        p, obj = self.p, mujoco.mjtObj
        d = mujoco.MjData(m)
        for i, dr in enumerate(p.drives):
            c = next((c for c in p.coupled if c.axis == dr.axis), None)
            if c is None or dr.model == "winch":  # a winch's line wraps its drum
                continue
            ten = mujoco.mj_name2id(m, obj.mjOBJ_TENDON, dr.spring)
            q = m.jnt_qposadr[mujoco.mj_name2id(m, obj.mjOBJ_JOINT, c.joint)]
            lengths = []
            for dq in (0.0, 1e-4):
                if m.nkey:
                    mujoco.mj_resetDataKeyframe(m, d, 0)
                else:
                    mujoco.mj_resetData(m, d)
                d.qpos[q] += dq
                mujoco.mj_kinematics(m, d)
                mujoco.mj_tendon(m, d)
                lengths.append(float(d.ten_length[ten]))
            slope = (lengths[1] - lengths[0]) / 1e-4
            if abs(slope) > 0.5 and (slope < 0) != (dr.side > 0):
                where = "+" if slope < 0 else "-"
                self.problem(f"drives[{i}].side",
                             f"side = {dr.side:g}, but its spring {dr.spring!r} pulls the floater "
                             f"towards {where}{'xyz'[dr.axis]} in {p.model.name} (moving "
                             f"{c.joint!r} towards +{'xyz'[dr.axis]} "
                             f"{'shortens' if slope < 0 else 'lengthens'} it)")

    def strokes(self, m, scenario) -> None:
        """Each coupled DOF's stroke limit (rthmt_mj/rig/limits.py: the PLC's trip on the
        floater along it) inside its joint's end stops (the MJCF's range less its margin):
        beyond them the floater hits the stops before the PLC trips."""
        import mujoco

        from .rig.limits import stroke_limit

        for j, c in enumerate(self.p.coupled):
            q = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, c.joint)
            if q < 0 or not m.jnt_limited[q]:
                continue
            lo, hi = (float(m.jnt_range[q, 0] + m.jnt_margin[q]),
                      float(m.jnt_range[q, 1] - m.jnt_margin[q]))
            limit, key = stroke_limit(scenario, self.p, j)
            if not -limit > lo or not limit < hi:
                self.problem(key, f"{limit:g} m is not inside the end stops of {c.joint!r} "
                             f"({lo:g} to {hi:g} m in {self.p.model.name}): the floater would "
                             "hit them before the PLC trips",
                             None if key.startswith("coupled[") else "the scenario")

    # ------------------------------------------------------------------ PLC
    def plc(self):
        from .plc.errors import PLCCompileError
        from .plc.runtime import PLC

        from .loop.plc_setup import package_iomap

        p = self.p
        try:
            plc = PLC.from_files([p.plc_sources, *p.extra_sources], p.plc_tasks,
                                 fp_exceptions=p.fp_exceptions)
        except (PLCCompileError, RthmtError) as exc:
            self.problem("plc.sources", f"the PLC does not compile: {' '.join(str(exc).split())}")
            return None, None
        for w in plc.warnings:  # TwinCAT's static-analysis warnings: shown, not problems
            print(f"rthmt: {w}", file=sys.stderr)
        try:
            iomap = package_iomap(p)
        except (PLCCompileError, RthmtError) as exc:
            self.problem("plc.io_map", " ".join(str(exc).split()))
            return plc, None
        return plc, iomap

    def symbol(self, plc, name: str, key: str, kind: str | None = None, source=None):
        try:
            sym = plc.symbol(name)
        except Exception as exc:
            self.problem(key, f"no PLC variable {name!r} ({' '.join(str(exc).split())})", source)
            return None
        if kind is not None and _kind(sym.type) != kind:
            self.problem(key, f"{name} is {sym.type}, the twin's signal needs {_wants(kind)}",
                         source)
        return sym

    def io_map(self, plc, iomap) -> None:
        produced, consumed = twin_signals(self.p)
        src = str(self.p.io_map)
        for section, side, signals, location in (("inputs", "produces", produced, "%Q*"),
                                                 ("outputs", "consumes", consumed, "%I*")):
            for name, signal in getattr(iomap, section).items():
                key = f"{section}.{name}"
                kind = signals.get(signal)
                if kind is None:
                    self.problem(key, f"the twin {side} no signal {signal!r} (the package's "
                                 f"[[drives]] and [[coupled]] name them: "
                                 f"{', '.join(sorted(signals)) or 'none'})", src)
                sym = self.symbol(plc, name, key, kind, src)
                if sym is not None and sym.location == location:
                    self.problem(key, f"{name} is AT {location}, the wrong side for [{section}]",
                                 src)
        mapped_out = set(iomap.outputs.values())
        for i, d in enumerate(self.p.drives):
            for role in DRIVE_OUT:
                if d.signals[role] not in mapped_out:
                    self.problem(f"drives[{i}].{role}", f"signal {d.signals[role]!r} is not in "
                                 f"the I/O map's [outputs] ({self.p.io_map.name}): the drive "
                                 "would get no command")
        mapped_in = set(iomap.inputs.values())
        for i, c in enumerate(self.p.coupled):
            if c.encoder not in mapped_in:
                self.problem(f"coupled[{i}].encoder", f"signal {c.encoder!r} is not in the I/O "
                             f"map's [inputs] ({self.p.io_map.name}): the PLC would not see it")

    def symbols(self, plc, scenario) -> None:
        from .loop.plc_setup import scenario_value

        p = self.p
        for role, name in p.scales.items():
            self.symbol(plc, name, f"scales.{role}", "real")
        for role, name in p.link.items():
            self.symbol(plc, name, f"link.{role}", LINK_KINDS.get(role))
        for i, c in enumerate(p.coupled):
            for role, name in c.link.items():
                self.symbol(plc, name, f"coupled[{i}].{role}", LINK_KINDS[role])
        for i, step in enumerate(p.start_up):
            for name, spec in step.writes.items():
                self.symbol(plc, name, f"start_up[{i}].writes.{name}")
                if isinstance(spec, dict):
                    for part in ("key", "per", "when"):
                        if spec.get(part):
                            self.scenario_key(scenario, spec[part],
                                              f"start_up[{i}].writes.{name}.{part}", scenario_value)
            for part in ("at", "when", "delay_s"):
                value = getattr(step, part)
                if isinstance(value, str):
                    self.scenario_key(scenario, value, f"start_up[{i}].{part}", scenario_value)
        for i, c in enumerate(p.constants):
            self.symbol(plc, c.symbol, f"constants[{i}].symbol")
            for part in ("key", "per"):
                if getattr(c, part):
                    self.scenario_key(scenario, getattr(c, part), f"constants[{i}].{part}",
                                      scenario_value)
        for name, (low, high, _) in p.software_limits.items():
            for sym in (low, high):
                self.symbol(plc, sym.lstrip("-"), f"software_limits.{name}")

    def scenario_key(self, scenario, key: str, where: str, scenario_value) -> None:
        try:
            value = scenario_value(scenario, key)
        except (AttributeError, KeyError):
            self.problem(where, f"{key!r} is no scenario key (rthmt keys lists them)")
            return
        if isinstance(value, float) and not math.isfinite(value):
            self.problem(where, f"{key} is not finite")

    # ------------------------------------------------------------------ one second
    def run_drives_off(self, scenario, seconds: float = 1.0) -> None:
        """The rig and its PLC for ``seconds`` with the drives off: the model steps, the PLC
        scans its inputs and its outputs reach the rig, nothing trips."""
        from .rig.concepts import make_rig
        from .scaling import check_plc_scales, for_scenario
        from .loop.plc_constants import package_constants, write_rig_constants
        from .loop.plc_setup import package_plc

        p = self.p
        try:
            scales = for_scenario(scenario)
            rig = make_rig(scenario, p, scenario.cycle_s, water=scenario.water, scales=scales,
                           seed=scenario.seed)
            plc = package_plc(p, scenario.cycle_s)
            plc.write(p.scales["length"], scales.length)
            plc.write(p.scales["force"], scales.force)
            check_plc_scales(plc, scales, p.scales)
            write_rig_constants(plc, package_constants(p, scenario))
            trip = plc.symbol(p.link["trip"])
            cause = plc.symbol(p.link["trip_cause"])
            for k in range(int(round(seconds / scenario.cycle_s))):
                plc.write_inputs(rig.inputs)
                out = plc.scan()
                if plc.stopped:
                    self.problem("plc.sources", f"the PLC stopped at cycle {k}: {plc.fault}")
                    return
                rig.cycle(out)
                if trip.get():
                    code = int(cause.get())
                    self.problem("trip_causes", f"the PLC tripped with the drives off at "
                                 f"t = {k * scenario.cycle_s:.3f} s: cause {code} "
                                 f"({p.trip_causes.get(code, 'not in [trip_causes]')})")
                    return
            for name, x in zip([c.joint for c in p.coupled], rig.position_m()):
                if not math.isfinite(x):
                    self.problem("coupled", f"{name} is not finite after {seconds} s")
        except Exception as exc:  # any failure of the run: one line, the package named
            self.problem("model", f"one second with the drives off failed: "
                         f"{type(exc).__name__}: {' '.join(str(exc).split())}")


def check_package(folder, scenario=None, run: bool = True) -> list[str]:
    """Every problem of the rig package in ``folder``, one line each ([] if it passes).
    ``scenario``: the parameters to run it with (default: its [defaults], kind rthmt);
    ``run``: also the second with the drives off (a run's preflight leaves it out: the run
    itself is that)."""
    import dataclasses

    from .config import build
    from .scenario import Scenario

    try:
        p = load_package(folder)
    except RthmtError as exc:
        return [" ".join(str(exc).split())]
    c = Checker(p)
    if scenario is None:
        try:
            scenario = build(Scenario, {**p.defaults, "kind": "rthmt"},
                             source=f"{p.source} [defaults]")
        except RthmtError as exc:
            return [" ".join(str(exc).split())]
    scenario = dataclasses.replace(scenario, rig=dataclasses.replace(
        scenario.rig, package=str(p.folder), model=p.model.name))
    # what a run refuses of the scenario's rig values (rthmt_mj/loop/plc_constants.py)
    from .loop.plc_constants import check_rig_constants

    try:
        check_rig_constants(scenario, f"{p.source} [defaults]")
    except RthmtError as exc:
        c.problems.append(" ".join(str(exc).split()))
    model = c.model()
    if model is not None:
        c.strokes(model, scenario)
    plc, iomap = c.plc()
    if plc is not None:
        if iomap is not None:
            c.io_map(plc, iomap)
        c.symbols(plc, scenario)
    if run and model is not None and plc is not None and not c.problems:
        c.run_drives_off(scenario)
    return c.problems
