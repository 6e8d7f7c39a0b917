"""``rthmt rig check DIR``: is a rig package (rthmt_mj/rig/package.py) one the loop can run?

Loads the MJCF and finds every name the package gives it; compiles the PLC; checks that every
name in the I/O map exists on both sides (the PLC variable, AT %I* or %Q* as its side says,
and the twin's signal) with compatible types (counts and status words an integer, force
rings and link quantities a REAL), that the coupled DOFs' and the link's symbols, the
start-up's and the constants' exist, that each drive's spring hangs on its drive and no
spring on the floater is left out of [[drives]], that each encoder's PLC variable is of its
type; then runs the rig and its PLC for one second with the drives off and holds the floater
1 cm along each coupled axis (the PLC's measured position must follow it, the same way).
Every problem is one line naming the file and the key; none means the package passes. An ST
default that differs from its [[constants]] value is a warning.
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
        self.warnings: list[str] = []  # keys warned of (printed to stderr)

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
            self.attachments(m)
        return m

    @staticmethod
    def _slope(m, d, tendon: int, qadr: int) -> float:
        """d(tendon length) / d(qpos[qadr]) at the keyframe (or qpos0)."""
        import mujoco

        lengths = []
        for dq in (0.0, 1e-4):
            if m.nkey:
                mujoco.mj_resetDataKeyframe(m, d, 0)
            else:
                mujoco.mj_resetData(m, d)
            d.qpos[qadr] += dq
            mujoco.mj_kinematics(m, d)
            mujoco.mj_tendon(m, d)
            lengths.append(float(d.ten_length[tendon]))
        return (lengths[1] - lengths[0]) / 1e-4

    def attachments(self, m) -> None:
        """Each drive's spring hooked to its drive (its length changes with the drive's joint),
        and no spring on the floater that is no drive's: the twin records and judges the
        force of the package's springs only, so an undeclared one (a coil to the frame) would
        be left out of every force and criterion."""
        import mujoco

        p, obj = self.p, mujoco.mjtObj
        d = mujoco.MjData(m)
        springs = set()
        for i, dr in enumerate(p.drives):
            ten = mujoco.mj_name2id(m, obj.mjOBJ_TENDON, dr.spring)
            springs.add(ten)
            if dr.model == "winch":
                continue
            q = m.jnt_qposadr[mujoco.mj_name2id(m, obj.mjOBJ_JOINT, dr.joint)]
            if abs(self._slope(m, d, ten, q)) < 0.5:
                self.problem(f"drives[{i}].spring", f"tendon {dr.spring!r} does not change "
                             f"with the drive's joint {dr.joint!r} in {p.model.name}: it is "
                             "not hooked to the drive")
        for t in range(m.ntendon):
            if t in springs or m.tendon_stiffness[t] <= 0:
                continue
            for c in p.coupled:
                q = m.jnt_qposadr[mujoco.mj_name2id(m, obj.mjOBJ_JOINT, c.joint)]
                if abs(self._slope(m, d, t, q)) > 0.5:
                    name = mujoco.mj_id2name(m, obj.mjOBJ_TENDON, t)
                    self.problem("drives", f"tendon {name!r} (stiffness "
                                 f"{m.tendon_stiffness[t]:g} N/m) pulls the floater along "
                                 f"{c.joint!r} in {p.model.name} but is no [[drives]] entry's "
                                 "spring: the twin's forces and criteria would leave it out")
                    break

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
            slope = self._slope(m, d, ten, q)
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
                continue
            # TwinCAT links a terminal's channel only to a variable of its own type
            for name, signal in iomap.inputs.items():
                if signal != c.encoder:
                    continue
                try:
                    typ = str(plc.symbol(name).type).upper()
                except Exception:  # noqa: BLE001 - named above as no PLC variable
                    continue
                if typ != c.encoder_type:
                    self.problem(f"inputs.{name}", f"{name} is {typ}, the encoder "
                                 f"{c.encoder!r} counts as {c.encoder_type} "
                                 f"(coupled[{i}].encoder_type): its channel would not link",
                                 src)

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

    def constant_defaults(self, plc, scenario) -> None:
        """Each [[constants]] symbol's ST default is the package's value: the twin writes the
        value at start-up, but a PLC built from this ST (`rthmt plc export` into TwinCAT, the
        real rig behind `rthmt bridge`) runs with the default (a REAL's rounding allowed)."""
        from .loop.plc_constants import package_constants

        try:
            constants = package_constants(self.p, scenario)
        except Exception:  # noqa: BLE001 - a bad key is named by symbols() above
            return
        where = {c.symbol: i for i, c in enumerate(self.p.constants)}
        for c in constants:
            try:
                held = float(plc.read(c.symbol))
            except Exception:  # noqa: BLE001 - no such symbol: named above
                continue
            if abs(held - c.value) > 1e-6 * max(1.0, abs(c.value)):
                # a warning, not a problem: the ST may hold its listing's own value on purpose
                # (the thesis' springOffset1/2 are the real rig's, recalibrated by its ST at
                # startRTHMT), but the lab should know which value its hardware starts with
                i = where.get(c.symbol)
                key = f"constants[{i}]" if i is not None else "constants"
                print(f"rthmt: warning: {self.p.source}: key '{key}': the ST's default "
                      f"{c.symbol} = {held:g}, the package's {c.key} = {c.value:g}: the twin "
                      f"writes {c.value:g} at start-up, a PLC built from this ST (TwinCAT, the "
                      f"bridge) starts with {held:g}", file=sys.stderr)
                self.warnings.append(key)

    def force_ranges(self, m, scenario) -> None:
        """A drive's MJCF forcerange is replaced by the drive model's limit
        (drive.peak_force_n, lowered by I2t): a different one in the MJCF is warned of, since
        the design check and the run use the key's."""
        import mujoco

        peak = scenario.drive.peak_force_n
        for i, d in enumerate(self.p.drives):
            a = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, d.actuator)
            if a < 0 or d.model == "winch" or not m.actuator_forcelimited[a]:
                continue
            lo, hi = (float(x) for x in m.actuator_forcerange[a])
            if abs(hi - peak) > 1e-9 * peak or abs(lo + peak) > 1e-9 * peak:
                print(f"rthmt: warning: {self.p.source}: key 'drives[{i}].actuator': "
                      f"{d.actuator!r} has forcerange {lo:g} {hi:g} N in {self.p.model.name}; "
                      f"the twin limits the drive to drive.peak_force_n = {peak:g} N (set it "
                      "in the package's [defaults.drive])", file=sys.stderr)
                self.warnings.append(f"drives[{i}].actuator")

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
            if not p.in_water:  # in water the PLC's surge is the tracker's, not the encoder's
                self.encoder_direction(rig, plc)
        except Exception as exc:  # any failure of the run: one line, the package named
            self.problem("model", f"one second with the drives off failed: "
                         f"{type(exc).__name__}: {' '.join(str(exc).split())}")


    # a floater held this far from where it stands, for this many cycles (a filter in the
    # PLC's measurement settles): its measured position must move as far, the same way
    ENCODER_PROBE_M = 0.01
    ENCODER_PROBE_CYCLES = 300

    def encoder_direction(self, rig, plc) -> None:
        """Each coupled DOF's encoder as the package says it counts (encoder_sign,
        encoder_bit_m) and as the ST reads it: the floater held ENCODER_PROBE_M towards +axis,
        the PLC's measured position ([[coupled]] position) must move by it, not against it
        (a wrong sign would run with the force's sign inverted and say nothing)."""
        mdl = rig.model
        start = list(rig.position_m())
        drives = list(mdl.drive_positions_m())
        for j, c in enumerate(self.p.coupled):
            sym = plc.symbol(c.link["position"])
            before = float(sym.get())
            moved = list(start)
            moved[j] += self.ENCODER_PROBE_M
            for _ in range(self.ENCODER_PROBE_CYCLES):
                mdl.set_positions(moved, drives)
                rig._update_inputs()
                plc.write_inputs(rig.inputs)
                plc.scan()
            ratio = (float(sym.get()) - before) / self.ENCODER_PROBE_M
            mdl.set_positions(start, drives)
            if ratio < 0:
                self.problem(f"coupled[{j}].encoder_sign", f"the floater moved "
                             f"{self.ENCODER_PROBE_M * 1e3:g} mm towards +{'xyz'[c.axis]} and the "
                             f"PLC's {c.link['position']} moved {ratio * self.ENCODER_PROBE_M * 1e3:.3g} mm: "
                             "the encoder counts the other way from what the ST reads")
            elif not 0.5 < ratio < 2.0:
                self.problem(f"coupled[{j}].encoder_bit_m", f"the floater moved "
                             f"{self.ENCODER_PROBE_M * 1e3:g} mm and the PLC's {c.link['position']} "
                             f"{ratio * self.ENCODER_PROBE_M * 1e3:.3g} mm: the encoder's count "
                             "is not the one the ST reads")


def check_package(folder, scenario=None, run: bool = True, warn: bool | None = None) -> list[str]:
    """Every problem of the rig package in ``folder``, one line each ([] if it passes).
    ``scenario``: the parameters to run it with (default: its [defaults], kind rthmt);
    ``run``: also the second with the drives off (a run's preflight leaves it out: the run
    itself is that); ``warn``: also the warnings (ST defaults, force ranges) on stderr
    (default: with ``run``, as `rthmt rig check` does; a run's preflight does not repeat them
    on every run)."""
    warn = run if warn is None else warn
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
        if warn and not c.problems:
            c.constant_defaults(plc, scenario)  # warnings only
    if warn and model is not None:
        c.force_ranges(model, scenario)  # warnings only
    if run and model is not None and plc is not None and not c.problems:
        c.run_drives_off(scenario)
    return c.problems
