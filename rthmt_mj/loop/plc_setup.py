"""A rig package's PLC (its sources and I/O map, rthmt_mj/rig/package.py) and its start-up
procedure (thesis appendix E for the shipped rigs) as a scripted sequence: timed writes of
PLC symbols, each waiting for its condition."""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..errors import ConfigError
from ..plc.iomap import load_iomap
from ..plc.runtime import PLC
from ..rig.limits import dof_name, stroke_limit
from ..rig.optical import uses_tracking
from ..rig.package import in_water, load_package, package_of, shipped
from ..rig.springs import drive_limit, springs_of
from .tracking import hold_cycles, trip_cycles

# the dry rig's trip causes (rigs/dry/rig.toml [trip_causes]): one name per drive, as in the
# plots: the left drive moors, the right one makes the waves
TRIP_CAUSES = load_package(shipped("dry")).trip_causes


def software_limits_m(plc, package, s) -> dict:
    """The PLC's software limits in metres (its counts times the encoder bit), as the PLC
    holds them: for the report to draw beside the drives (the package's [software_limits])."""
    def value(symbol):
        return -plc.read(symbol[1:]) if symbol.startswith("-") else plc.read(symbol)

    out = {}
    for name, (low, high, per) in package.software_limits.items():
        scale = scenario_value(s, per) if per else 1.0
        out[name] = [value(low) * scale, value(high) * scale]
    return out


def package_plc(package, cycle_s: float = 0.001, sources: str = "",
                engine: str = "interpreted") -> PLC:
    """The package's PLC from its sources, or from ``sources`` (rthmt.plc_sources: a TwinCAT
    project or folder holding the same programs; the I/O map stays the package's), on the
    ``engine`` (rthmt.plc_engine: "interpreted", the reference, or "compiled",
    rthmt_mj/plc/flat_runtime.py)."""
    paths = [sources or package.plc_sources] + list(package.extra_sources)
    plc = PLC.from_files(paths, package.plc_tasks, cycle_s=cycle_s,
                         iomap=package_iomap(package), fp_exceptions=package.fp_exceptions)
    if engine == "interpreted":
        return plc
    from ..plc.flat_runtime import make_plc  # numba: only when asked for

    return make_plc(plc, engine, package.fp_exceptions)


def package_iomap(package):
    """The package's I/O map; a list of maps in rig.toml ([plc] io_map) merged in order."""
    iomap = load_iomap(package.io_map)
    for extra in package.extra_io_maps:
        more = load_iomap(extra)
        iomap.inputs.update(more.inputs)
        iomap.outputs.update(more.outputs)
        iomap.safe.update(more.safe)
    return iomap


def rig_plc(cycle_s: float = 0.001, sources: str = "") -> PLC:
    """The thesis' dry rig's PLC (rigs/dry: rthmt_mj/rigs/dry/plc and its rig_io.toml)."""
    return package_plc(load_package(shipped("dry")), cycle_s, sources)


@dataclass
class Step:
    time_s: float | None  # None: ``delay_s`` after the step or event ``after``
    name: str
    writes: dict = field(default_factory=dict)
    wait_for: str | None = None  # a BOOL-valued condition name understood by Sequence
    action: str | None = None  # a hook the loop performs (e.g. 'start_fem')
    done: bool = False
    after: str | None = None  # an earlier step's name or an event (rig.package.EVENTS)
    delay_s: float = 0.0


class Sequence:
    """Steps run in order; a step is due at its time (or ``delay_s`` after the step or the
    event it is timed after, once that has happened) once its condition holds."""

    def __init__(self, steps: list[Step]):
        self.steps = steps
        self.log: list[tuple[float, str]] = []
        self.times: dict = {}  # when each step was done, and each event marked

    def mark(self, event: str, t_s: float) -> None:
        """Event ``event`` (rig.package.EVENTS) happens at ``t_s``."""
        self.times[event] = t_s

    def due(self, t_s: float, conditions: dict) -> list[Step]:
        out = []
        for step in self.steps:
            if step.done:
                continue
            at = step.time_s
            if step.after is not None:
                if step.after not in self.times:
                    break
                at = self.times[step.after] + step.delay_s
            if t_s + 1e-12 < at:
                break
            if step.wait_for and not conditions.get(step.wait_for, False):
                break
            step.done = True
            self.times.setdefault(step.name, t_s)
            self.log.append((t_s, step.name))
            out.append(step)
        return out

    @property
    def finished(self) -> bool:
        return self.steps[-1].done


def stamp_lead_s(cfg) -> float:
    """How much later the numerical side's time stamp (HybridRun: the end of the FEM sub-step
    whose force it is) is than the surge measurement that force answers, for the PLC's
    measured loop delay (FB_SurgePredictor): it depends on the link's predictor inside the
    link step (link.substep_prediction). "linear" and "smooth": sub-step j starts at the surge
    moved by j h (on smooth's cubic, as on linear's line), so each force answers the surge h
    before its stamp; "hold": sub-step j's force
    answers the surge (j + 1) h before its stamp, (n + 1) h / 2 on average. The surge is a
    cycle old when MAIN sends it, and PlcTime counts the present scan: the two cancel."""
    h = cfg.link.step_s / cfg.link.substeps
    if cfg.link.substep_prediction == "hold":
        return 0.5 * (cfg.link.substeps + 1) * h
    return h


def scenario_value(s, key: str):
    """A scenario key's value ("rthmt.rampstep_cycles"), one by a drive's or a coupled DOF's
    name (spring.NAME.*, limit.NAME, stroke.NAME, below), or one the loop derives from them:
    derived.delay_compensation_s, derived.wave_amplitude_x_counts / _y_counts (the sine's
    amplitude split by rthmt.wave_heading_deg), derived.waves_on."""
    r = s.rthmt
    if key.startswith("derived."):
        heading = math.radians(r.wave_heading_deg)
        derived = {
            # the compensators of docs/explanation/compensation.md (rigs/dry, rigs/hull [[start_up]]):
            # a fixed horizon if rthmt.delay_compensation_s is set, else the PLC measures it
            "delay_compensation_s": lambda: r.delay_compensation_s or 0.004,
            "delay_compensation_measured": lambda: not r.delay_compensation_s,
            "stamp_lead_s": lambda: stamp_lead_s(s),
            "delay_compensation_or_guard": lambda: r.delay_compensation or r.stability_guard,
            "drive_compensation": lambda: r.drive_feedforward or r.adaptive_compensation,
            "wave_amplitude_x_counts": lambda: r.wave_amplitude_counts * math.cos(heading),
            "wave_amplitude_y_counts": lambda: r.wave_amplitude_counts * math.sin(heading),
            "waves_on": lambda: r.waves != "none",
            # the floater's surge from the optical tracker (rthmt_mj/loop/tracking.py)
            "tracking": lambda: uses_tracking(s.tracking, in_water(s.rig)),
            "tracking_hold_cycles": lambda: hold_cycles(s.tracking, s.cycle_s),
            "tracking_trip_cycles": lambda: trip_cycles(s.tracking, s.cycle_s)}
        if key[8:] not in derived:
            raise KeyError(key)
        return derived[key[8:]]()
    if key.startswith("spring."):
        # a spring's own value by its drive's name: spring.NAME.stiffness_n_per_m,
        # spring.NAME.preelongation_m (rthmt_mj/rig/springs.py)
        _, name, what = (key.split(".") + ["", ""])[:3]
        pkg = package_of(s.rig)
        names = [d.name for d in pkg.drives]
        if name not in names or what not in ("stiffness_n_per_m", "preelongation_m"):
            raise KeyError(key)
        return getattr(springs_of(pkg, s.rig)[names.index(name)], what)
    if key.startswith("limit."):
        # a drive's software limit by its name (m): limit.NAME (rig.drives.NAME.software_limit_m,
        # else the key its package names; rthmt_mj/rig/springs.py: drive_limit)
        name = key[6:]
        drives = {d.name: d for d in package_of(s.rig).drives}
        if name not in drives:
            raise KeyError(key)
        return drive_limit(s, drives[name])[0]
    if key.startswith("stroke."):
        # a coupled DOF's stroke limit by its name (m): stroke.surge, stroke.sway
        # (rig.coupled.NAME.stroke_limit_m, [[coupled]] stroke_limit_m, rig.surge_limit_m;
        # rthmt_mj/rig/limits.py)
        pkg = package_of(s.rig)
        names = [dof_name(c) for c in pkg.coupled]
        if key[7:] not in names:
            raise KeyError(key)
        return stroke_limit(s, pkg, names.index(key[7:]))[0]
    value = s
    for part in key.split("."):
        value = getattr(value, part)
    return value


def spec_value(s, spec):
    """A rig.toml value (rthmt_mj.rig.package): a literal, or {key, per, factor, equals}."""
    if not isinstance(spec, dict):
        return spec
    value = scenario_value(s, spec["key"])
    if "equals" in spec:
        return value == spec["equals"]
    if spec.get("per"):
        value = value / scenario_value(s, spec["per"])
    if spec.get("factor", 1.0) != 1.0:
        value = value * spec["factor"]
    return value


def start_up(package, s) -> Sequence:
    """The package's [[start_up]] steps for scenario ``s``: a step (or a write) with ``when``
    only when that key's value is true."""
    steps, skipped = [], []
    for i, spec in enumerate(package.start_up):
        if spec.when and not scenario_value(s, spec.when):
            skipped.append(spec.name)
            continue
        if spec.after in skipped:
            raise ConfigError(f"timed after {spec.after!r}, a step this scenario leaves out "
                              "(its when)", str(package.source), f"start_up[{i}].after")
        writes = {sym: spec_value(s, v) for sym, v in spec.writes.items()
                  if not (isinstance(v, dict) and v.get("when") and not scenario_value(s, v["when"]))}

        def seconds(value):
            return scenario_value(s, value) if isinstance(value, str) else float(value)

        at = None if spec.after is not None else seconds(spec.at)
        steps.append(Step(at, spec.name, writes, wait_for=spec.wait_for, action=spec.action,
                          after=spec.after, delay_s=seconds(spec.delay_s)))
    return Sequence(steps)
