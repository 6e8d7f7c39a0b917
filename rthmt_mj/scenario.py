"""Scenario schema: what a TOML file in scenarios/ may hold, with defaults and checks.

A scenario file holds only what differs from these defaults. ``load_scenario`` reads it, applies
``--set`` overrides and validates everything before any run folder is made.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

from .config import ConfigError, apply_overrides, build, field, load_toml, non_negative, one_of, positive
from .rig.params import DriveConfig, RigConfig

KINDS = ("decay", "friction_static", "friction_kinetic", "drive_sine", "drive_step")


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
    if r.spring_linear_min_m >= r.spring_linear_max_m:
        raise ConfigError("must be below rig.spring_linear_max_m", source, "rig.spring_linear_min_m")


def resolved(s: Scenario) -> dict:
    return dataclasses.asdict(s)
