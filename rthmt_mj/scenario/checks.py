"""The checks a scenario passes after its fields' own: the physical range of each value, the
bounds that keep a run finite, and what one kind of run needs; every error names the key."""
from __future__ import annotations

import dataclasses
import re

import numpy as np

from ..config import ConfigError
from ..rig.limits import dof_name, stroke_limit
from ..rig.package import package_of
from ..rig.springs import springs_of
from .schema import QUALIFICATION_KINDS, Scenario

# Bounds on values that no field check covers: each keeps a run finite in time and memory or
# its physics meaningful; the reason stands beside each (docs/reference/exit-codes.md lists them).
MAX_DURATION_S = 86_400.0  # a day of model time: days of computing at the twin's speed
MAX_CYCLE_S = 0.1  # a PLC task cycle; TwinCAT's are 1-10 ms
MIN_PHYSICS_STEP_S = 1e-6  # below it a run of seconds is billions of MuJoCo steps
MAX_LINK_S = 1.0  # link step, latency, jitter, late: the thesis' link is 8 ms, delays a few ms
MAX_ELEMENTS_PER_LINE = 500  # the banded FEM's cost grows with it; decks use 20-60
MAX_WAVE_COMPONENTS = 5000  # a JONSWAP sea is well resolved by 100-500 components
MAX_CYCLES = 100_000_000  # counters and cycles (watchdog, ramp, settle): over a day at 1 ms
MAX_MAP_CELLS = 400  # stability map: each cell is a simulation of map.duration_s
MAX_NAME = 80  # characters in a run name (file names allow 255 with the time stamp)
NAME_PATTERN = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.+-]*")


# Physical range of each parameter (low, high; both inclusive). The field checks say > 0 or
# >= 0; these say what a rig of this kind (a 1 m rail, tens of newtons, a basin of metres)
# can be. Each bound is generous, orders of magnitude around the shipped value: it catches
# typos and absurd input, not unusual tests. [choice, issue 20]
RANGES: dict[str, tuple[float, float]] = {
    "rig.spring_stiffness_n_per_m": (1e-3, 1e5),
    "rig.spring_preelongation_m": (0.0, 5.0), "rig.spring_length_home_m": (0.0, 5.0),
    "rig.spring_linear_min_m": (0.0, 5.0), "rig.spring_linear_max_m": (0.0, 5.0),
    "rig.friction_static_n": (0.0, 1e3), "rig.friction_kinetic_n": (0.0, 1e3),
    "rig.stick_velocity_m_per_s": (0.0, 1.0), "rig.presliding_displacement_m": (0.0, 0.01),
    "rig.stribeck_peak_n": (0.0, 1e3), "rig.stribeck_velocity_m_per_s": (1e-5, 1.0),
    "rig.viscous_friction_n_s_per_m": (0.0, 1e3),
    "rig.drive_wagon_mass_kg": (0.01, 1e3), "rig.drive_wagon_friction_n": (0.0, 1e4),
    "rig.start_position_scatter_m": (0.0, 0.2),
    "drive.velocity_kp_a_per_m_per_s": (1e-3, 1e5), "drive.velocity_ti_s": (1e-5, 10.0),
    "drive.force_constant_n_per_a": (1e-3, 1e3), "drive.peak_force_n": (1e-3, 1e5),
    "drive.continuous_force_n": (1e-3, 1e5), "drive.thermal_time_constant_s": (1e-3, 1e5),
    "drive.position_bit_m": (1e-12, 1e-3), "drive.velocity_raw_bit_m_per_s": (1e-12, 1e-2),
    "decay.release_offset_m": (-1.0, 1.0), "decay.release_scatter_m": (0.0, 0.1),
    "decay.rest_velocity_m_per_s": (1e-6, 1.0),
    "friction.force_ramp_n_per_s": (1e-4, 1e4), "friction.breakaway_displacement_m": (1e-9, 0.1),
    "friction.tow_speed_m_per_s": (1e-4, 10.0), "friction.tow_distance_m": (1e-3, 2.0),
    "friction.tow_stiffness_n_per_m": (1e-3, 1e6), "friction.tow_damping_n_s_per_m": (0.0, 1e5),
    "friction.settle_distance_m": (0.0, 2.0),
    "sine.period_s": (0.01, 1e3), "sine.skip_periods": (0.0, 1e4),
    "rthmt.wave_period_s": (0.01, 1e3), "rthmt.friction_compensation_n": (0.0, 1e3),
    "rthmt.delay_compensation_order": (1, 3), "rthmt.delay_compensation_spacing_cycles": (1, 42),
    "rthmt.drive_lag_s": (0.0, 0.1), "rthmt.guard_window_s": (1e-3, 100.0),
    "rthmt.guard_warn_j": (0.0, 1e3), "rthmt.guard_trip_j": (0.0, 1e3),
    "rthmt.guard_trip_cycles": (1, 32767),
    "rthmt.decay_release_m": (-1.0, 1.0), "rthmt.decay_pull_s": (1e-3, MAX_DURATION_S),
    "rthmt.hs_full_m": (1e-3, 50.0), "rthmt.tp_full_s": (0.1, 60.0),
    "rthmt.jonswap_gamma": (1.0, 10.0), "rthmt.env_force_amplitude_n": (1e-6, 1e4),
    "reference.fem_step_s": (1e-5, 1.0),
    "pullout.step_m": (1e-7, 0.1), "pullout.max_offset_m": (1e-3, 5.0),
    "pullout.record_every_m": (1e-4, 5.0),
    "map.duration_s": (0.01, MAX_DURATION_S),
    "scale.length": (1.0, 1e3), "scale.force": (1.0, 1e5),
    "water.density_kg_per_m3": (500.0, 2000.0), "water.depth_m": (0.01, 100.0),
    "water.column_ca": (0.0, 10.0), "water.column_cd": (0.0, 10.0),
    "water.pontoon_ca_heave": (0.0, 10.0), "water.pontoon_cd_heave": (0.0, 10.0),
    "water.pontoon_ca_surge": (0.0, 10.0), "water.pontoon_cd_surge": (0.0, 10.0),
    "water.wave_height_full_m": (1e-3, 50.0), "water.wave_period_full_s": (0.1, 60.0),
    "water.hs_full_m": (1e-3, 50.0), "water.tp_full_s": (0.1, 60.0),
    "water.jonswap_gamma": (1.0, 10.0), "water.drift_coefficient": (0.0, 10.0),
    "water.waves_start_s": (0.0, MAX_DURATION_S), "water.ramp_s": (0.0, MAX_DURATION_S),
}
for _key in ("drives_on_s", "calibrate_s", "start_s", "run_s", "waves_s", "stop_after_trip_s",
             "delay_compensation_s"):
    RANGES[f"rthmt.{_key}"] = (0.0, 1e9)  # start-up times: 1e9 s is "never" (pullout.toml)


def _get(obj, dotted: str):
    for part in dotted.split("."):
        obj = getattr(obj, part)
    return obj


def check_name(name: str, source: str, key: str = "name") -> None:
    """A run or campaign name becomes a folder name: no path separators, no '..', bounded."""
    if len(name) > MAX_NAME:
        raise ConfigError(f"at most {MAX_NAME} characters, got {len(name)}", source, key)
    if name and (not NAME_PATTERN.fullmatch(name) or ".." in name):
        raise ConfigError(f"{name!r} is not a folder name: use letters, digits and _ . + - "
                          "(no path separators, no '..')", source, key)


def _range(value, source, key, low=None, high=None, low_open=False):
    from ..inputs import number

    number(value, source, key, low=low, high=high, low_open=low_open)


def _check_values(s: Scenario, source: str) -> None:
    """Range checks the field checks do not make (the issue-20 list of unchecked values)."""
    check_name(s.name, source)
    for key, (low, high) in RANGES.items():
        _range(_get(s, key), source, key, low=low, high=high)
    if not 0 <= s.seed < 2 ** 63:
        raise ConfigError(f"must be >= 0 (a numpy seed), got {s.seed}", source, "seed")
    _range(s.duration_s, source, "duration_s", high=MAX_DURATION_S)
    _range(s.cycle_s, source, "cycle_s", high=MAX_CYCLE_S)
    _range(s.rig.physics_step_s, source, "rig.physics_step_s", low=MIN_PHYSICS_STEP_S)
    if s.duration_s / s.cycle_s > MAX_CYCLES:
        raise ConfigError(f"duration_s / cycle_s is more than {MAX_CYCLES} cycles", source,
                          "duration_s")
    if s.duration_s < 10 * s.cycle_s:
        raise ConfigError(f"must be at least 10 PLC cycles ({10 * s.cycle_s:g} s)", source,
                          "duration_s")
    d = s.drive
    if d.kv_per_s is not None:
        _range(d.kv_per_s, source, "drive.kv_per_s", low=0, low_open=True, high=1e4)
    if d.velocity_limit_m_per_s is not None:
        _range(d.velocity_limit_m_per_s, source, "drive.velocity_limit_m_per_s", low=0,
               low_open=True, high=100.0)
    k = s.link
    for key in ("step_s", "latency_s", "jitter_s", "late_s"):
        _range(getattr(k, key), source, f"link.{key}", low=0, high=MAX_LINK_S)
    for key in ("drop_probability", "late_probability"):
        _range(getattr(k, key), source, f"link.{key}", low=0, high=1)
    if not 0 < k.substeps <= 1000:
        raise ConfigError(f"must be 1-1000, got {k.substeps}", source, "link.substeps")
    rig = s.rig
    pkg = package_of(rig)
    names = [d.name for d in pkg.drives]
    for name in rig.drives:
        if name not in names:
            raise ConfigError(f"the rig package {pkg.name} has no drive {name!r} (its drives: "
                              f"{', '.join(names)})", source, f"rig.drives.{name}")
    dof_names = [dof_name(c) for c in pkg.coupled]
    for name in rig.coupled:
        if name not in dof_names:
            raise ConfigError(f"the rig package {pkg.name} has no coupled DOF {name!r} (its "
                              f"coupled DOFs: {', '.join(dof_names)})", source,
                              f"rig.coupled.{name}")
    _check_inputs(s, pkg, dof_names, source)
    for d, sp in zip(pkg.drives, springs_of(pkg, rig)):
        if sp.preelongation_m >= rig.spring_length_home_m:
            scenario_own = (rig.drives.get(d.name) is not None
                            and rig.drives[d.name].spring_preelongation_m is not None)
            if scenario_own:
                raise ConfigError(f"{sp.preelongation_m:g} m of pre-elongation at a home length "
                                  f"of {rig.spring_length_home_m:g} m: it must be shorter than "
                                  "rig.spring_length_home_m", source,
                                  f"rig.drives.{d.name}.spring_preelongation_m")
            own = d.spring_preelongation_m is not None
            raise ConfigError(f"{sp.preelongation_m:g} m of pre-elongation of {d.spring} at a "
                              f"home length of {rig.spring_length_home_m:g} m leaves it a natural "
                              f"length of {rig.spring_length_home_m - sp.preelongation_m:.4g} m: "
                              "it must be shorter than rig.spring_length_home_m",
                              pkg.source if own else source,
                              f"drives[{pkg.drives.index(d)}].spring_preelongation_m" if own
                              else "rig.spring_preelongation_m")
    r = s.rthmt
    for key, low in (("watchdog_cycles", 0), ("rampstep_cycles", 1)):
        value = getattr(r, key)
        if not low <= value <= MAX_CYCLES:
            raise ConfigError(f"must be {low}-{MAX_CYCLES}, got {value}"
                              + (" (0 would divide the start ramp by zero)" if low else ""),
                              source, f"rthmt.{key}")
    _range(r.wave_heading_deg, source, "rthmt.wave_heading_deg", low=-360, high=360)
    _range(abs(r.wave_amplitude_counts), source, "rthmt.wave_amplitude_counts", high=1e9)
    if not 0 <= s.pullout.settle_cycles <= MAX_CYCLES:
        raise ConfigError(f"must be 0-{MAX_CYCLES}", source, "pullout.settle_cycles")
    if s.pullout.max_offset_m / s.pullout.step_m > MAX_CYCLES:
        raise ConfigError("pullout.max_offset_m / step_m is too many cycles", source,
                          "pullout.step_m")
    if not 0 <= s.fem.elements_per_line <= MAX_ELEMENTS_PER_LINE:
        raise ConfigError(f"must be 0 (the deck's NumSegs) to {MAX_ELEMENTS_PER_LINE}, got "
                          f"{s.fem.elements_per_line}", source, "fem.elements_per_line")
    if not 1 <= s.water.components <= MAX_WAVE_COMPONENTS:
        raise ConfigError(f"must be 1-{MAX_WAVE_COMPONENTS}", source, "water.components")
    # the rail is about a metre; the end switches sit a few dm either side [6.4]
    _range(s.rig.end_switch_m, source, "rig.end_switch_m", low=0.05, high=5.0)
    # a carriage of grams makes MuJoCo's step unstable at once; a 406 kg hull is the
    # heaviest shipped (lambda 60), 10 t is far beyond any basin model
    _range(s.rig.carriage_mass_kg, source, "rig.carriage_mass_kg", low=0.1, high=1e4)
    if s.kind == "drive_step":
        _range(abs(s.step.step_m), source, "step.step_m", low=0, low_open=True,
               high=s.rig.end_switch_m)
    if s.kind == "drive_sine":
        _range(s.sine.amplitude_m, source, "sine.amplitude_m", high=s.rig.end_switch_m)
    if s.kind in QUALIFICATION_KINDS:
        q = s.qualification
        if not q.frequencies_hz:
            raise ConfigError("needs at least one frequency", source, "qualification.frequencies_hz")
        for i, f in enumerate(q.frequencies_hz):
            # above half the 100 Hz force rings' rate a sine is not measured
            _range(f, source, f"qualification.frequencies_hz[{i}]", low=0, low_open=True,
                   high=50.0)
        _range(q.force_amplitude_n, source, "qualification.force_amplitude_n", high=1e3)
        _range(q.motion_amplitude_m, source, "qualification.motion_amplitude_m",
               high=stroke_limit(s, pkg, 0)[0])
        _range(q.motion_period_s, source, "qualification.motion_period_s", low=0.05,
               high=1e3)
        _range(abs(q.constant_force_n), source, "qualification.constant_force_n", high=1e3)
        _range(q.hold_stiffness_n_per_m, source, "qualification.hold_stiffness_n_per_m",
               high=1e7)
        _range(q.periods_per_frequency, source, "qualification.periods_per_frequency",
               high=1e3)
    if s.kind == "stability_map":
        m = s.map
        if not m.latencies_s:
            raise ConfigError("needs at least one latency", source, "map.latencies_s")
        if len(m.latencies_s) > MAX_MAP_CELLS:
            raise ConfigError(f"more than {MAX_MAP_CELLS} latencies", source, "map.latencies_s")
        _range(m.mass_max_kg, source, "map.mass_max_kg", low=m.mass_min_kg, low_open=True,
               high=1e4)
        if (m.mass_max_kg - m.mass_min_kg) / m.mass_tolerance_kg > 2 ** 20:
            raise ConfigError("mass range over tolerance needs more than 20 bisections", source,
                              "map.mass_tolerance_kg")
        for i, v in enumerate(m.latencies_s):
            _range(v, source, f"map.latencies_s[{i}]", low=0, high=MAX_LINK_S)
        _range(m.duration_s, source, "map.duration_s", high=MAX_DURATION_S)


# the largest input force (N, rig scale): a thousand times the gantry's coil force, beyond
# any lab floater's drives (the AL3806's 1400 N peak)
MAX_INPUT_N = 1e4


def _check_inputs(s: Scenario, pkg, dof_names: list, source: str) -> None:
    """[[rthmt.inputs]] (rthmt_mj/rig/excitation.py): on a coupled DOF of the package, of an
    N-DOF hybrid run (the one whose recording has the input per DOF), while coupled."""
    from ..rig.excitation import AxisInput

    for i, c in enumerate(s.rthmt.inputs):
        key = f"rthmt.inputs[{i}]"
        if c.dof not in dof_names:
            raise ConfigError(f"the rig package {pkg.name} has no coupled DOF {c.dof!r} (its "
                              f"coupled DOFs: {', '.join(dof_names)})", source, f"{key}.dof")
        if len(dof_names) < 2 or s.kind not in ("rthmt", "rthmt_2dof"):
            raise ConfigError("force inputs are for a hybrid run of a rig package with 2 or "
                              "more coupled DOFs (its recording has input_force_<a>_n)",
                              source, key)
        if c.start_s < s.rthmt.run_s:
            raise ConfigError(f"starts at {c.start_s:g} s, before the floater is coupled at "
                              f"rthmt.run_s = {s.rthmt.run_s:g} s", source, f"{key}.start_s")
        if c.end_s <= c.start_s:
            raise ConfigError(f"must be after start_s = {c.start_s:g} s", source, f"{key}.end_s")
        _range(abs(c.amplitude_n), source, f"{key}.amplitude_n", high=MAX_INPUT_N)
        # above half the PLC's rate a sine is not a force the loop can apply
        _range(c.frequency_hz, source, f"{key}.frequency_hz", high=0.5 / s.cycle_s)
        if c.kind == "file":
            if not c.file:
                raise ConfigError("kind = \"file\" needs a file (CSV of t_s, force_n)", source,
                                  f"{key}.file")
            f = AxisInput(c).file[1]  # the file's own errors name it and its line
            if np.max(np.abs(f)) > MAX_INPUT_N:
                raise ConfigError(f"{c.file}: a force beyond {MAX_INPUT_N:g} N", source,
                                  f"{key}.file")
        elif c.file:
            raise ConfigError(f"a file is read for kind = \"file\" only (kind = {c.kind!r})",
                              source, f"{key}.file")


# a decay holds the carriage this long before it pulls and releases it
# (rthmt_mj/procedures/dry.py run_decay): a shorter run has no decay to measure
DECAY_HOLD_S = 0.2


def _check(s: Scenario, source: str) -> None:
    _check_values(s, source)
    if s.kind == "decay" and s.duration_s < DECAY_HOLD_S + 10 * s.cycle_s:
        raise ConfigError(f"a decay holds {DECAY_HOLD_S:g} s before its release: at least "
                          f"{DECAY_HOLD_S + 10 * s.cycle_s:g} s, got {s.duration_s:g}",
                          source, "duration_s")
    ratio = s.cycle_s / s.rig.physics_step_s
    if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
        raise ConfigError("the PLC cycle must be an integer multiple of rig.physics_step_s",
                          source, "cycle_s")
    r = s.rig
    if s.kind == "rthmt_2dof":
        if s.rthmt.waves == "series":
            raise ConfigError("the 2-DOF rig runs the environmental sine or no waves", source,
                              "rthmt.waves")
        if s.fem.backend != "rthmt":
            raise ConfigError("the 2-DOF rig runs our FEM only (its start needs the lines' "
                              "horizontal equilibrium from our statics)", source, "fem.backend")
    if s.water.waves != "none" and not package_of(r).in_water:
        raise ConfigError("waves in the basin need a floater in water: a rig package with "
                          "in_water = true (rthmt_mj/rigs/hull)", source, "water.waves")
    if s.kind == "pullout":
        pkg = package_of(r)
        for k in ("pullout", "pullout_step", "pullout_encoder", "pullout_surge"):
            if k not in pkg.link:
                raise ConfigError(f"{pkg.source}: key 'link.{k}': missing, and a pull-out test "
                                  "needs the PLC's pull-out mode", source, "kind")
    if s.kind == "rthmt_2dof" and s.tracking.sensor == "tracking":
        raise ConfigError("the 2-DOF rig's PLC reads its encoders only", source,
                          "tracking.sensor")
    if r.spring_linear_min_m >= r.spring_linear_max_m:
        raise ConfigError("must be below rig.spring_linear_max_m", source, "rig.spring_linear_min_m")


def resolved(s: Scenario) -> dict:
    return dataclasses.asdict(s)
