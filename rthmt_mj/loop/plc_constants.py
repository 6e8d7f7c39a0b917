"""The rig quantities that the PLC's Structured Text also holds, written into the PLC at
start-up as an operator sets them in TwinCAT, and checked there like the scales (which
``rthmt_mj.scaling.check_plc_scales`` writes and checks).

Each constant names the PLC symbol and the scenario key it comes from; the twin writes the
value at start-up and refuses a PLC that then holds something else, naming both. An ST
default that differs from the package's value is overwritten in the twin, so `rthmt rig
check` warns of it (a PLC built from that ST starts with its default).
A scenario whose quantities the rig's code cannot hold together (a software limit outside the
end switches, a friction feed-forward larger than the friction it compensates) is refused
before the run with its key named.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..errors import ConfigError
from ..rig.package import load_package, shipped

DINT_MAX = 2**31 - 1


@dataclass(frozen=True)
class PlcConstant:
    symbol: str  # the PLC symbol, as TwinCAT names it
    key: str  # the scenario key it comes from
    value: float


def rig_constants_1dof(s) -> list[PlcConstant]:
    """The dry rig's programs (rigs/dry [[constants]]: rthmt_mj/rigs/dry/plc)."""
    return package_constants(load_package(shipped("dry")), s)


def rig_constants_2dof(s) -> list[PlcConstant]:
    """The 2-DOF rig's programs (rigs/2dof [[constants]]: one FB_Axis per axis)."""
    return package_constants(load_package(shipped("2dof")), s)


def package_constants(package, s) -> list[PlcConstant]:
    """The package's [[constants]]: each PLC symbol with its scenario key's value (divided
    by ``per``'s, times ``factor``)."""
    from .plc_setup import spec_value

    return [PlcConstant(c.symbol, c.key, spec_value(s, {"key": c.key, "per": c.per,
                                                        "factor": c.factor}))
            for c in package.constants]


def check_rig_constants(s, source: str | None = None) -> None:
    """Refuse a scenario whose quantities the rig's code cannot hold together."""
    from ..rig.package import package_of
    from ..rig.springs import drive_limit

    rig, drive = s.rig, s.drive
    # the software limits of the drives the rig has (a one-drive rig has one)
    limits = {key: limit for limit, key in (drive_limit(s, d) for d in package_of(rig).drives)}
    for key, limit in limits.items():
        if limit >= rig.end_switch_m:
            raise ConfigError(f"{limit} m is not inside the end switches at rig.end_switch_m = "
                              f"{rig.end_switch_m} m: the switch would cut the drive first",
                              source, key)
        if limit / drive.position_bit_m > DINT_MAX:
            raise ConfigError(f"{limit} m is beyond a DINT set point of "
                              f"{drive.position_bit_m} m per bit", source, key)
    if s.rthmt.friction_compensation and s.rthmt.friction_compensation_n > rig.friction_kinetic_n:
        raise ConfigError(f"a feed-forward of {s.rthmt.friction_compensation_n} N exceeds the "
                          f"rig's kinetic friction rig.friction_kinetic_n = "
                          f"{rig.friction_kinetic_n} N: the PLC would push the carriage",
                          source, "rthmt.friction_compensation_n")


def write_rig_constants(plc, constants: list[PlcConstant]) -> None:
    for c in constants:
        plc.write(c.symbol, c.value)
    check_rig_constants_in_plc(plc, constants)


def check_rig_constants_in_plc(plc, constants: list[PlcConstant]) -> None:
    """The PLC must hold what the scenario says (tolerance: a REAL's rounding)."""
    for c in constants:
        held = float(plc.read(c.symbol))
        if abs(held - c.value) > 1e-9 * max(1.0, abs(c.value)):
            raise ConfigError(f"the PLC holds {c.symbol} = {held:g}, the scenario {c.value:g}",
                              None, c.key)
