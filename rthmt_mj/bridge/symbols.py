"""The PLC symbols the bridge reads and writes (appendix D's HlaToTwinCat used the first
three), configurable by a TOML file (the defaults: the shipped dry rig's rig.toml):

    surge = "..."        # read: surge, already full scale (the PLC scales it)
    force = "..."        # write: summed horizontal FEM force, full scale
    time = "..."         # write: FEM time, full scale; the PLC's watchdog watches it
    fault = "..."        # write: TRUE on a fault of the numerical side
    end = "..."          # read: the test is over, stop cleanly
    clock = "..."        # read: the PLC's clock (s) with the surge
    safe_force_n = 0.0   # what the bridge writes before it gives up

A rig package gives them all (``symbols_of``): its [[coupled]] to_fem / from_fem per DOF, its
[link] fem_time, fault, run_ended and clock; a symbol file then renames single ones (surge and
force are the first DOF's; the others' names are the package's own).
"""
from __future__ import annotations

import dataclasses
import functools
import re
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import ConfigError
from ..inputs import number, read_toml

# An ADS symbol name: dotted identifiers with optional [index] (TwinCAT allows up to 255
# characters in a symbol path).
SYMBOL_PATTERN = re.compile(r"[A-Za-z_][A-Za-z0-9_]*(\[[0-9]+\])?(\.[A-Za-z_][A-Za-z0-9_]*(\[[0-9]+\])?)*")
MAX_SYMBOL = 255
# |safe_force_n| bound, full scale: the rig's 1400 N peak [5] times lambda^3 at lambda 60 is
# 3e8 N; a safe force beyond that is a typo (it is written when the link gives up).
MAX_SAFE_FORCE_N = 3e8
# The PLC types each slot must have in the twin's program (checked by check_types)
REAL_SLOTS = ("surge", "force", "time", "clock")
BOOL_SLOTS = ("fault", "end")


# the most coupled DOFs a package has (rig/package.py: 1 to 6)
MAX_DOFS = 6


@functools.lru_cache(maxsize=1)
def _dry_symbols() -> dict:
    """The shipped dry rig's slots: what the bridge uses without a package (its rig.toml names
    them; no module here spells a thesis symbol)."""
    from ..rig.package import load_package, shipped

    dry = symbols_of(load_package(shipped("dry")))
    return {slot: getattr(dry, slot) for slot in ("surge", "force", "time", "fault", "end",
                                                  "clock")}


def _dry(slot: str):
    return field(default_factory=lambda: _dry_symbols()[slot])


@dataclass(frozen=True)
class Symbols:
    """The bridge's symbols; by default the shipped dry rig's (its rig.toml)."""
    surge: str = _dry("surge")
    force: str = _dry("force")
    time: str = _dry("time")
    fault: str = _dry("fault")
    end: str = _dry("end")
    clock: str = _dry("clock")
    safe_force_n: float = 0.0
    # the second to sixth coupled DOFs: (to_fem, from_fem) each, in [[coupled]] order
    more: tuple = ()

    @property
    def to_fem(self) -> tuple:
        """Each coupled DOF's displacement the PLC sends (full scale), in [[coupled]] order."""
        return (self.surge, *(a for a, _ in self.more))

    @property
    def from_fem(self) -> tuple:
        """Each coupled DOF's force the PLC receives (full scale)."""
        return (self.force, *(b for _, b in self.more))

    def names(self) -> list:
        """Every symbol, once: what a duplicate check and a server need."""
        return [self.clock, *self.to_fem, *self.from_fem, self.time, self.fault, self.end]


def symbols_of(package, source: str | None = None) -> Symbols:
    """The ADS symbols of a rig package (rig/package.py): its [[coupled]] DOFs' to_fem and
    from_fem, its [link] fem_time, fault, clock and run_ended. A package without the clock or
    the end flag cannot be served over ADS: the error names its file and key."""
    src = source or str(package.source)
    for key in ("clock", "run_ended"):
        if key not in package.link:
            what = "clock (s)" if key == "clock" else "end-of-test flag"
            raise ConfigError(f"the ADS bridge needs the PLC's {what}: add link.{key} (a PLC "
                              "symbol) to the package", src, f"link.{key}")
    if len(package.coupled) > MAX_DOFS:
        raise ConfigError(f"at most {MAX_DOFS} coupled DOFs over ADS", src, "coupled")
    c = package.coupled
    return Symbols(surge=c[0].link["to_fem"], force=c[0].link["from_fem"],
                   time=package.link["fem_time"], fault=package.link["fault"],
                   end=package.link["run_ended"], clock=package.link["clock"],
                   more=tuple((d.link["to_fem"], d.link["from_fem"]) for d in c[1:]))


def load_symbols(path: str | Path | None, base: Symbols | None = None) -> Symbols:
    """Read a symbol file (rthmt_mj.inputs front door) over ``base`` (a package's
    ``symbols_of``; the defaults above without one); every error names the file and key."""
    base = base if base is not None else Symbols()
    if path is None:
        return base
    src = str(path)
    table = read_toml(path, "symbol file")
    known = [k for k in Symbols.__dataclass_fields__ if k != "more"]
    for key, value in table.items():
        if key not in known:
            raise ConfigError(f"unknown key (known: {', '.join(known)})", src, key)
        if key == "safe_force_n":
            number(value, src, key, low=-MAX_SAFE_FORCE_N, high=MAX_SAFE_FORCE_N)
        elif not isinstance(value, str):
            raise ConfigError(f"expected a symbol name (a string), got {value!r}", src, key)
        elif len(value) > MAX_SYMBOL or not SYMBOL_PATTERN.fullmatch(value):
            raise ConfigError(f"{value[:60]!r} is not an ADS symbol name (dotted identifiers, "
                              f"at most {MAX_SYMBOL} characters)", src, key)
    symbols = dataclasses.replace(base, **{k: (float(v) if k == "safe_force_n" else v)
                                          for k, v in table.items()})
    names = [n.lower() for n in symbols.names()]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise ConfigError(f"one symbol for two slots: {', '.join(dup)}", src)
    return symbols


def slots(symbols: Symbols) -> dict:
    """slot -> symbol: the shared image's slots (bridge/server.py), the other DOFs' as
    surge_1 / force_1, ... in [[coupled]] order."""
    out = {"clock": symbols.clock, "surge": symbols.surge, "force": symbols.force,
           "time": symbols.time, "fault": symbols.fault, "end": symbols.end}
    for i, (to_fem, from_fem) in enumerate(symbols.more, start=1):
        out[f"surge_{i}"], out[f"force_{i}"] = to_fem, from_fem
    return out


def check_types(symbols: Symbols, types: dict[str, str], source: str = "--symbols") -> None:
    """``types``: slot -> the PLC type name of its symbol. REAL/LREAL for the numbers, BOOL for
    the flags, or a ConfigError naming the slot (a force written into a BOOL is lost)."""
    names = slots(symbols)
    for slot, name in types.items():
        want = ("BOOL",) if slot in BOOL_SLOTS else ("REAL", "LREAL")
        if name.upper() not in want:
            raise ConfigError(f"{names[slot]} is a {name}, the {slot} needs "
                              f"{' or '.join(want)}", source, slot)
