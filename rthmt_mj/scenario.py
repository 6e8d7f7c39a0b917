"""Scenario schema: what a TOML file in scenarios/ may hold, with defaults and checks.

A scenario file holds only what differs from these defaults. ``load_scenario`` reads it, applies
``--set`` overrides and validates everything before any run folder is made.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

from .config import ConfigError, apply_overrides, build, field, load_toml, non_negative, one_of, positive
from .loop.link import LinkConfig
from .rig.optical import TrackingConfig
from .rig.params import DriveConfig, RigConfig
from .water.params import WaterConfig

KINDS = ("decay", "friction_static", "friction_kinetic", "drive_sine", "drive_step", "rthmt",
         "pullout", "stability_map", "rthmt_2dof")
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
    deck: str = field("decks/asgard_b_2line.txt", doc="MoorDyn deck, relative to scenarios/")
    elements_per_line: int = field(0, doc="0: the deck's NumSegs")
    seabed_friction: bool = field(True, doc="the deck's FrictionCoefficient")


@dataclass(frozen=True)
class RTHMTConfig:
    # start-up procedure, appendix E (times in s from the start of the run)
    drives_on_s: float = field(0.05, check=non_negative)
    calibrate_s: float = field(0.3, check=non_negative, doc="spring offsets vs force rings")
    start_s: float = field(0.5, check=non_negative, doc="startRTHMT")
    run_s: float = field(0.6, check=non_negative, doc="runRTHMT")
    waves_s: float = field(2.0, check=non_negative, doc="TurnOnWaves (diTime reset)")
    waves: str = field("sine", check=one_of("sine", "series", "none"))
    wave_amplitude_counts: float = field(3.0e6, doc="[C.7] fAmp, right drive counts")
    wave_period_s: float = field(5.0, check=positive, doc="[C.7] fPeriod")
    # 2-DOF rig only (kind rthmt_2dof): the direction the waves travel, from +x towards +y
    wave_heading_deg: float = field(0.0, doc="2-DOF rig: wave direction off the surge axis")
    rampstep_cycles: int = field(10000, doc="[C.5] start ramp of the mooring drive")
    stop_after_trip_s: float = field(1.0, check=non_negative)
    watchdog_cycles: int = field(50, doc="MAIN.WatchdogCycles: trip after so many cycles "
                                      "without a new force (0: off) [assumption]")
    friction_compensation: bool = field(False, doc="PLC feed-forward of Coulomb friction")
    friction_compensation_n: float = field(3.40, check=non_negative, doc="[table 8.1] kinetic")
    delay_compensation: bool = field(False, doc="PLC extrapolation of the surge to the FEM")
    delay_compensation_s: float = field(0.0, check=non_negative,
                                        doc="0: the link's latency + half a sub-step")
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
    masses_kg: list[float] = field([1.0, 2.0, 3.0, 4.0, 6.0, 8.0, 10.0, 15.0])
    latencies_s: list[float] = field([0.0, 0.004, 0.008, 0.016, 0.024])
    duration_s: float = field(8.0, check=positive)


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


def load_scenario(path: str | Path, overrides: list[str] = (), seed: int | None = None) -> Scenario:
    """Read, override and validate a scenario; errors name the file and the key."""
    path = Path(path)
    table = load_toml(path)
    source = str(path) + (" (with --set)" if overrides else "")
    table = apply_overrides(table, list(overrides), source)
    if seed is not None:
        table["seed"] = seed
    table.setdefault("name", path.stem)
    scenario = build(Scenario, table, source=source)
    _check(scenario, source)
    return scenario


def _check(s: Scenario, source: str) -> None:
    ratio = s.cycle_s / s.rig.physics_step_s
    if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
        raise ConfigError("the PLC cycle must be an integer multiple of rig.physics_step_s",
                          source, "cycle_s")
    r = s.rig
    if s.kind == "rthmt_2dof":
        if r.model != "rig.xml":
            raise ConfigError("the 2-DOF rig has its own model (models/rig_2dof.xml); leave "
                              "rig.model at \"rig.xml\"", source, "rig.model")
        if s.rthmt.waves == "series":
            raise ConfigError("the 2-DOF rig runs the environmental sine or no waves", source,
                              "rthmt.waves")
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
