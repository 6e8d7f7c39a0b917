"""Scenario schema: what a TOML file in scenarios/ may hold, with defaults and checks.

A scenario file holds only what differs from these defaults. ``load_scenario`` reads it, applies
``--set`` overrides and validates everything before any run folder is made.
"""
from __future__ import annotations

import copy
import dataclasses
import re
from dataclasses import dataclass
from pathlib import Path

from .config import ConfigError, apply_overrides, build, field, load_toml, non_negative, one_of, positive
from .design.params import DesignConfig
from .loop.link import LinkConfig
from .rig.actuation import ActuationConfig
from .rig.optical import TrackingConfig
from .rig.params import DriveConfig, RigConfig
from .shipped import SCENARIOS_DIR
from .water.params import WaterConfig

KINDS = ("decay", "friction_static", "friction_kinetic", "drive_sine", "drive_step", "rthmt",
         "pullout", "stability_map", "rthmt_2dof", "load_tracking", "disturbance_rejection")
# the actuators' qualification tests (J. Mar. Sci. Eng. 12, 1669, 2024), rthmt_mj/loop/qualification.py
QUALIFICATION_KINDS = ("load_tracking", "disturbance_rejection")
DRY_KINDS = KINDS[:5]


@dataclass(frozen=True)
class DecayConfig:
    release_offset_m: float = field(0.25, doc="[8.1] pulled out 0.25 m and released")
    # Released by hand: the release point scatters [assumption: 5 mm standard deviation].
    release_scatter_m: float = field(0.005, check=non_negative, doc="[assumption]")
    rest_velocity_m_per_s: float = field(0.002, check=positive,
                                         doc="below this speed for good, the carriage is at rest")


@dataclass(frozen=True)
class FrictionTestConfig:
    # Static: a slow pull until the carriage moves [8.2.1].
    force_ramp_n_per_s: float = field(0.5, check=positive, doc="[assumption] slow pull")
    breakaway_displacement_m: float = field(2e-5, check=positive,
                                            doc="'until a displacement occurred' [8.2.1]")
    # Kinetic: tow at constant speed through a force ring [8.2.2].
    tow_speed_m_per_s: float = field(0.15, check=positive, doc="[8.2.2]")
    tow_distance_m: float = field(0.3, check=positive, doc="each direction [assumption]")
    tow_stiffness_n_per_m: float = field(2000.0, check=positive, doc="tow line + ring [assumption]")
    tow_damping_n_s_per_m: float = field(400.0, check=non_negative,
                                         doc="[assumption] near critical for 15 kg")
    settle_distance_m: float = field(0.1, check=non_negative,
                                     doc="towed distance left out of the mean")


@dataclass(frozen=True)
class SineConfig:
    period_s: float = field(2.0, check=positive, doc="[8.0.1]")
    amplitude_m: float = field(0.05, check=positive, doc="[assumption]")
    drive: str = field("left", check=one_of("left", "right"))
    skip_periods: float = field(1.0, check=non_negative, doc="transient left out")


@dataclass(frozen=True)
class StepConfig:
    step_m: float = field(0.06, doc="600 000 bit [8.0.1]")
    rest_before_s: float = field(0.5, check=non_negative)
    drive: str = field("left", check=one_of("left", "right"))


@dataclass(frozen=True)
class FEMConfig:
    deck: str = field("decks/asgard_b_2line.txt",
                      doc="MoorDyn deck; a relative path is read against the scenario file's "
                          "folder, or against the working directory when given with --set "
                          "(the default is relative to scenarios/)")
    elements_per_line: int = field(0, doc="0: the deck's NumSegs")
    seabed_friction: bool = field(True, doc="the deck's FrictionCoefficient")
    # the numerical substructure: our FEM, or MoorDyn (the OSU test bed's) in a worker
    # process at the deck's own mesh and dtM (elements_per_line does not apply to it)
    backend: str = field("rthmt", check=one_of("rthmt", "moordyn"), doc="rthmt | moordyn")


@dataclass(frozen=True)
class RTHMTConfig:
    # start-up procedure, appendix E (times in s from the start of the run)
    drives_on_s: float = field(0.05, check=non_negative)
    calibrate_s: float = field(0.3, check=non_negative, doc="spring offsets vs force rings")
    start_s: float = field(0.5, check=non_negative, doc="startRTHMT")
    run_s: float = field(0.6, check=non_negative, doc="runRTHMT")
    waves_s: float = field(2.0, check=non_negative, doc="TurnOnWaves (diTime reset)")
    waves: str = field("sine", check=one_of("sine", "series", "none"))
    wave_amplitude_counts: float = field(3.0e6, doc="[C.7] fAmp, right drive counts (advanced: "
                                         "the force keys below say it in newtons)")
    # The sine's force on the floater, k_spring x the environmental drive's amplitude: in N
    # on the rig, or full scale (rthmt_mj.scaling); either sets wave_amplitude_counts
    wave_force_amplitude_n: float | None = field(None, doc="rig scale, N at the floater")
    wave_force_amplitude_full_n: float | None = field(None, doc="full scale, N")
    wave_period_s: float = field(5.0, check=positive, doc="[C.7] fPeriod")
    # 2-DOF rig only (kind rthmt_2dof): the direction the waves travel, from +x towards +y
    wave_heading_deg: float = field(0.0, doc="2-DOF rig: wave direction off the surge axis")
    rampstep_cycles: int = field(10000, doc="[C.5] start ramp of the mooring drive")
    stop_after_trip_s: float = field(1.0, check=non_negative)
    watchdog_cycles: int = field(50, doc="MAIN.WatchdogCycles: trip after so many cycles "
                                      "without a new force (0: off) [assumption]")
    plc_sources: str = field("", doc="the PLC's sources: a TwinCAT .plcproj, a folder of "
                             ".TcPOU/.TcGVL/.TcDUT or .st files ('': the rig's .st files)")
    friction_compensation: bool = field(False, doc="PLC feed-forward of Coulomb friction")
    friction_compensation_n: float = field(3.40, check=non_negative, doc="[table 8.1] kinetic")
    # delay compensation (issue 17, docs/compensation.md), each an ST function block:
    # (a) polynomial extrapolation of the surge sent to the FEM (MAIN.fbSurgePredictor)
    delay_compensation: bool = field(False, doc="(a) PLC extrapolation of the surge to the FEM")
    delay_compensation_order: int = field(2, doc="(a) polynomial order, 1 to 3")
    delay_compensation_spacing_cycles: int = field(8, doc="(a) cycles between its samples "
                                                          "(8: the link step)")
    delay_compensation_s: float = field(0.0, check=non_negative,
                                        doc="(a) horizon; 0: the loop delay the PLC measures")
    # (b) feed-forward of the mooring drive: the inverse of its identified first-order lag
    drive_feedforward: bool = field(False, doc="(b) PLC phase lead for the mooring drive")
    drive_lag_s: float = field(0.0133, check=non_negative,
                               doc="(b) the drive's tau [identified: drive_sine with the RTHMT "
                                   "tuning, 13.28 ms lag at 0.5 Hz; docs/compensation.md]")
    # (c) adaptive: the drive's gain and delay identified online (Chae et al. 2013)
    adaptive_compensation: bool = field(False, doc="(c) PLC adaptive time-series compensator")
    # friction: an online estimate replaces friction_compensation_n (then its start value)
    friction_estimator: bool = field(False, doc="estimate the carriage friction online")
    # the online stability guard (MAIN.fbGuard, TripCause 10) [choice: thresholds calibrated
    # on instability.toml and rthmt_regular.toml seed 0, docs/compensation.md]
    stability_guard: bool = field(False, doc="energy-based stability guard, trip cause 10")
    guard_window_s: float = field(1.0, check=positive, doc="the guard's leak time constant")
    guard_warn_j: float = field(0.015, check=non_negative, doc="warning threshold (J)")
    guard_trip_j: float = field(0.03, check=non_negative, doc="trip threshold (J)")
    guard_trip_cycles: int = field(20, doc="cycles above the trip threshold before it trips")
    decay_release_m: float = field(0.0, doc="pull the carriage out by this much from run_s, "
                                             "hold 1 s, release (0: no decay)")
    decay_pull_s: float = field(3.0, check=positive, doc="duration of the slow pull-out")
    # irregular sea (waves = "series"): JONSWAP, full scale, first order + slow drift
    hs_full_m: float = field(14.7, check=positive, doc="[table 4.2]")
    tp_full_s: float = field(17.2, check=positive, doc="[table 4.2]")
    jonswap_gamma: float = field(3.3, check=positive, doc="[assumption] DNV default")
    env_force_amplitude_n: float = field(15.0, check=positive,
                                         doc="rig force of a 1-sigma wave force [assumption]")


@dataclass(frozen=True)
class ReferenceConfig:
    enabled: bool = field(True)
    fem_step_s: float = field(0.004, check=positive, doc="model time")


@dataclass(frozen=True)
class PulloutConfig:
    step_m: float = field(0.0002, check=positive, doc="surge increment per cycle (model)")
    max_offset_m: float = field(1.0, check=positive, doc="model scale; 30 m full scale")
    settle_cycles: int = field(50, doc="cycles held at each recorded offset")
    record_every_m: float = field(0.1, check=positive, doc="model scale")


@dataclass(frozen=True)
class MapConfig:
    """The stability map: at each latency, bisection on the carriage mass between
    mass_min_kg and mass_max_kg down to mass_tolerance_kg; a probe is stable when its run of
    duration_s completes without a trip and the command force's oscillation in the loop's
    band stays below oscillation_limit_n (0: trips only)."""
    latencies_s: list[float] = field([0.0, 0.004, 0.008, 0.016, 0.024])
    mass_min_kg: float = field(0.25, check=positive)
    mass_max_kg: float = field(40.0, check=positive)
    mass_tolerance_kg: float = field(0.25, check=positive, doc="issue 14 item 8")
    duration_s: float = field(8.0, check=positive)
    # K(iw) for the linear model: the amplitude of the forced oscillation, full scale
    # [assumption: 0.1 m, 3 mm on the rig, the size of the runaway's start]
    stiffness_amplitude_full_m: float = field(0.1, check=positive)
    # A loop whose runaway grows slowly, or settles in a limit cycle, completes a short probe
    # without a trip (measured, RTHMT tuning, 32 ms: 11 kg holds a 3 Hz oscillation of 7.8 N
    # RMS in the command, 40 % of the wave force, for 10 s without tripping). Unstable also:
    # the RMS of the command (GVL.FromJava) band-passed to oscillation_band_hz over the
    # probe's last wave period above oscillation_limit_n [choice: 2 N, 11 % of the C.7 sine's
    # 18.3 N; measured in these probes: friction kicks of stable loops 1.1-1.6 N, growing or
    # limit-cycling loops 2.5-7.8 N]
    oscillation_limit_n: float = field(2.0, check=non_negative)
    oscillation_band_hz: list[float] = field([2.0, 8.0], doc="the runaway's band, 2.7-4.5 Hz")


@dataclass(frozen=True)
class QualificationConfig:
    """The actuators' two benchmark tests (J. Mar. Sci. Eng. 12, 1669, 2024). load_tracking:
    the floater held, stepped sines of force at ``frequencies_hz`` (model scale); gain and phase
    of the measured force against the commanded one. disturbance_rejection: the floater moved
    through a sine of ``motion_amplitude_m`` at ``motion_period_s`` while the actuation is asked
    for ``constant_force_n``; the force error's RMS, peak and spectrum."""
    frequencies_hz: list[float] = field([0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 3.0, 5.0],
                                        doc="model scale, 0.05-5 Hz (issue 18)")
    force_amplitude_n: float = field(2.0, check=positive,
                                     doc="[assumption] the size of the rig's mooring forces")
    periods_per_frequency: float = field(3.0, check=positive, doc="periods fitted per sine")
    settle_s: float = field(0.5, check=non_negative, doc="left out after each change")
    # the floater held: a stiff, well damped grip [assumption: 2e5 N/m, 2000 N s/m]
    hold_stiffness_n_per_m: float = field(2.0e5, check=positive, doc="[assumption]")
    hold_damping_n_s_per_m: float = field(2.0e3, check=non_negative, doc="[assumption]")
    # the large motion: 0.15 m at 2 s (4.5 m at 11 s full scale at the dry rig's 1:30)
    # [assumption: a large surge inside the springs' linear range and the +-0.4 m limit]
    motion_amplitude_m: float = field(0.15, check=positive, doc="[assumption]")
    motion_period_s: float = field(2.0, check=positive, doc="[assumption]")
    motion_periods: float = field(4.0, check=positive, doc="full-amplitude periods measured")
    constant_force_n: float = field(0.0, doc="the force asked during the motion")
    start_s: float = field(1.0, check=non_negative, doc="after appendix E's start-up")


@dataclass(frozen=True)
class ScaleConfig:
    """Model to full scale (rthmt_mj.scaling does the converting). The dry rig's PLC uses the
    thesis' non-physical pair [5.2.3, C.1]; a Froude-scaled hull in fresh water uses lambda
    and lambda (1025 / 1000)^(1/3). The twin writes both into the PLC (scaleDisp,
    scaleForce) at start-up."""
    length: float = field(30.0, check=positive, doc="[C.1] scaleDisp")
    force: float = field(34.0, check=positive, doc="[C.1] scaleForce")


@dataclass(frozen=True)
class Scenario:
    kind: str = field("decay", check=one_of(*KINDS))
    name: str = field("")
    description: str = field("")
    duration_s: float = field(20.0, check=positive)
    cycle_s: float = field(0.001, check=positive, doc="PLC cycle [6.2.6]")
    seed: int = field(0)
    rig: RigConfig = field(RigConfig())
    drive: DriveConfig = field(DriveConfig())
    decay: DecayConfig = field(DecayConfig())
    friction: FrictionTestConfig = field(FrictionTestConfig())
    sine: SineConfig = field(SineConfig())
    step: StepConfig = field(StepConfig())
    fem: FEMConfig = field(FEMConfig())
    link: LinkConfig = field(LinkConfig())
    rthmt: RTHMTConfig = field(RTHMTConfig())
    reference: ReferenceConfig = field(ReferenceConfig())
    pullout: PulloutConfig = field(PulloutConfig())
    map: MapConfig = field(MapConfig())
    scale: ScaleConfig = field(ScaleConfig())
    water: WaterConfig = field(WaterConfig())
    # the floater's surge sensor: encoder on the rail, optical tracking (QTM) in water
    tracking: TrackingConfig = field(TrackingConfig())
    # where `rthmt design` turns a line from pass to warn to fail (rthmt_mj/design)
    design: DesignConfig = field(DesignConfig())
    # the mooring actuation (issue 18): the thesis' springs, a force-controlled drive, cables
    actuation: ActuationConfig = field(ActuationConfig())
    qualification: QualificationConfig = field(QualificationConfig())


def load_scenario(path: str | Path, overrides: list[str] = (), seed: int | None = None) -> Scenario:
    """Read, override and validate a scenario; errors name the file and the key."""
    path = Path(path)
    table = load_toml(path)
    source = str(path) + (" (with --set)" if overrides else "")
    _resolve_deck(table, path.resolve().parent)
    _resolve_package(table, path.resolve().parent, str(path))
    table = apply_overrides(table, list(overrides), source)
    if any(str(o).split("=", 1)[0].strip() == "fem.deck" for o in overrides):
        _resolve_deck(table, Path.cwd())
    if any(str(o).split("=", 1)[0].strip() == "rig.package" for o in overrides):
        _resolve_package(table, Path.cwd(), source)
    _package_defaults(table)
    if seed is not None:
        table["seed"] = seed
    # the file's name, made a plain folder name; a name given in the file is checked as is
    table.setdefault("name", re.sub(r"[^A-Za-z0-9_.+-]+|\.\.+", "_", path.stem).lstrip("._+-")[:MAX_NAME]
                     or "scenario")
    scenario = build(Scenario, table, source=source)
    scenario = with_package(scenario, source)
    _check(scenario, source)
    return _wave_force(scenario, table, source)


def _wave_force(s: Scenario, table: dict, source: str) -> Scenario:
    """The environmental sine given as a force (rig or full scale) becomes the drive's
    amplitude in counts: F / (k_spring x the set point's bit)."""
    r = s.rthmt
    given = [k for k in ("wave_amplitude_counts", "wave_force_amplitude_n",
                         "wave_force_amplitude_full_n")
             if isinstance(table.get("rthmt"), dict) and k in table["rthmt"]]
    if len(given) > 1:
        raise ConfigError(f"give one of rthmt.{', rthmt.'.join(given)}", source,
                          f"rthmt.{given[-1]}")
    force = r.wave_force_amplitude_n
    if r.wave_force_amplitude_full_n is not None:
        from .scaling import for_scenario

        force = for_scenario(s).force_to_model(r.wave_force_amplitude_full_n)
    if force is None:
        return s
    key = "rthmt.wave_force_amplitude_" + ("n" if r.wave_force_amplitude_n is not None
                                            else "full_n")
    _range(force, source, key, low=0, low_open=True)
    k = s.rig.spring_stiffness_n_per_m
    if force > k * s.drive.software_limit_right_m:
        raise ConfigError(f"{force:.4g} N on the rig needs the environmental drive beyond its "
                          f"software limit ({k:g} N/m x {s.drive.software_limit_right_m:g} m = "
                          f"{k * s.drive.software_limit_right_m:.4g} N)", source, key)
    counts = force / (k * s.drive.position_bit_m)
    return dataclasses.replace(s, rthmt=dataclasses.replace(r, wave_amplitude_counts=counts))


def _resolve_package(table: dict, folder: Path, source: str) -> None:
    """A rig.package made absolute: against ``folder``, or a shipped package's name."""
    from .rig.package import find_package

    rig = table.get("rig")
    if isinstance(rig, dict) and isinstance(rig.get("package"), str) and rig["package"]:
        rig["package"] = str(find_package(rig["package"], folder, source))


def _merge_under(table: dict, defaults: dict) -> None:
    for key, value in defaults.items():
        if isinstance(value, dict) and isinstance(table.get(key), dict):
            _merge_under(table[key], value)
        elif key not in table:
            table[key] = value


def _package_defaults(table: dict) -> None:
    """The rig package's [defaults] under the scenario's own values (checked as a scenario
    of their own first, so that an error names rig.toml and the key)."""
    from .rig.package import load_package

    rig = table.get("rig")
    if not (isinstance(rig, dict) and isinstance(rig.get("package"), str) and rig["package"]):
        return
    package = load_package(rig["package"])
    if package.defaults:
        build(Scenario, copy.deepcopy(package.defaults), source=f"{package.source} [defaults]")
        _merge_under(table, copy.deepcopy(package.defaults))


def with_package(s: Scenario, source: str | None = None) -> Scenario:
    """The scenario with its rig package named (an absolute rig.package) and rig.model its
    MJCF file's name: the package given, or the shipped one of the old rig.model value."""
    from .rig.package import LEGACY_MODELS, load_package, shipped, shipped_names

    r = s.rig
    if r.package:
        package = load_package(r.package)
        if r.model and r.model != package.model.name:
            raise ConfigError(f"the rig package {package.folder} has its own model "
                              f"({package.model.name}); leave rig.model out", source, "rig.model")
    else:
        if r.model and r.model not in LEGACY_MODELS:
            raise ConfigError(f"{r.model!r} is not a shipped model: name the rig as rig.package "
                              f"= \"rigs/NAME\" (shipped: {', '.join(shipped_names())})", source,
                              "rig.model")
        if s.kind == "rthmt_2dof" and r.model in ("", "rig.xml"):
            name = "2dof"  # the 2-DOF rig's package, as kind rthmt_2dof meant before packages
        else:
            name = LEGACY_MODELS.get(r.model, "dry")
        package = load_package(shipped(name))
    key = "rig.package" if r.package else "rig.model"
    if r.actuation:
        from .rig.concept_package import with_actuation

        with_actuation(package, r.actuation, source=source)
    if s.kind == "rthmt_2dof" and package.dof < 2:
        raise ConfigError(f"kind rthmt_2dof needs a rig package with 2 or more coupled DOFs; "
                          f"{package.name} couples {package.dof} (kind = \"rthmt\" runs any "
                          "package)", source, key)
    if package.dof >= 2 and s.kind == "rthmt":
        # the one loop (rthmt_mj/loop/hybrid.py) runs any N; the kind says the run's
        # criteria and report are per DOF (named for the first such rig, rigs/2dof)
        s = dataclasses.replace(s, kind="rthmt_2dof")
    elif package.dof != 1 and s.kind != "rthmt_2dof":
        raise ConfigError(f"kind {s.kind} runs on a 1-DOF rig package; {package.name} couples "
                          f"{package.dof}", source, key)
    return dataclasses.replace(s, rig=dataclasses.replace(
        r, package=str(package.folder), model=package.model.name))


def _resolve_deck(table: dict, folder: Path) -> None:
    """A relative fem.deck made absolute against ``folder`` (the scenario file's folder, or
    the working directory for --set), or the shipped deck of that name (rthmt_mj.shipped)
    where ``folder`` has none."""
    fem = table.get("fem")
    if isinstance(fem, dict) and isinstance(fem.get("deck"), str) and fem["deck"]:
        deck = Path(fem["deck"])
        if not deck.is_absolute():
            mine = folder / deck
            # a scenario copied out of the package (`rthmt examples`) without its decks/
            # still finds a shipped deck of the same relative name
            shipped = SCENARIOS_DIR / deck
            fem["deck"] = str(shipped if not mine.exists() and shipped.is_file() else mine)


# Bounds on values that no field check covers: each keeps a run finite in time and memory or
# its physics meaningful; the reason stands beside each (docs/cli-exit-codes.md lists them).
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
    from .inputs import number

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
               high=s.rig.surge_limit_m)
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


# a decay holds the carriage this long before it pulls and releases it
# (rthmt_mj/experiments/dry.py run_decay): a shorter run has no decay to measure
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
    if s.water.waves != "none" and r.model != "hull_in_water.xml":
        raise ConfigError("waves in the basin need a hull: rig.model = \"hull_in_water.xml\"",
                          source, "water.waves")
    if s.kind == "rthmt_2dof" and s.tracking.sensor == "tracking":
        raise ConfigError("the 2-DOF rig's PLC reads its encoders only", source,
                          "tracking.sensor")
    if r.spring_linear_min_m >= r.spring_linear_max_m:
        raise ConfigError("must be below rig.spring_linear_max_m", source, "rig.spring_linear_min_m")


def resolved(s: Scenario) -> dict:
    return dataclasses.asdict(s)
