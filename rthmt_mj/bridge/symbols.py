"""The PLC symbols the bridge reads and writes (appendix D's HlaToTwinCat used the first
three), configurable by a TOML file:

    surge = "MAIN.LRealFromPLC"      # read: surge, already full scale (the PLC scales it)
    force = "MAIN.DoubleFromJava"    # write: summed horizontal FEM force, full scale
    time = "MAIN.HlATime"            # write: FEM time, full scale; the PLC's watchdog watches it
    fault = "MAIN.bLinkFault"        # write: TRUE on a fault of the numerical side
    end = "MAIN.bRunEnded"           # read: the test is over, stop cleanly
    clock = "MAIN.PlcTime"           # read: the PLC's clock (s) with the surge
    safe_force_n = 0.0               # what the bridge writes before it gives up
"""
from __future__ import annotations

import re
from dataclasses import dataclass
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


@dataclass(frozen=True)
class Symbols:
    surge: str = "MAIN.LRealFromPLC"
    force: str = "MAIN.DoubleFromJava"
    time: str = "MAIN.HlATime"
    fault: str = "MAIN.bLinkFault"
    end: str = "MAIN.bRunEnded"
    clock: str = "MAIN.PlcTime"
    safe_force_n: float = 0.0


def load_symbols(path: str | Path | None) -> Symbols:
    """Read a symbol file (rthmt_mj.inputs front door); every error names the file and key."""
    if path is None:
        return Symbols()
    src = str(path)
    table = read_toml(path, "symbol file")
    known = Symbols.__dataclass_fields__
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
    symbols = Symbols(**{k: (float(v) if k == "safe_force_n" else v) for k, v in table.items()})
    names = [getattr(symbols, k).lower() for k in REAL_SLOTS + BOOL_SLOTS]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        raise ConfigError(f"one symbol for two slots: {', '.join(dup)}", src)
    return symbols


def check_types(symbols: Symbols, types: dict[str, str], source: str = "--symbols") -> None:
    """``types``: slot -> the PLC type name of its symbol. REAL/LREAL for the numbers, BOOL for
    the flags, or a ConfigError naming the slot (a force written into a BOOL is lost)."""
    for slot, name in types.items():
        want = ("REAL", "LREAL") if slot in REAL_SLOTS else ("BOOL",)
        if name.upper() not in want:
            raise ConfigError(f"{getattr(symbols, slot)} is a {name}, the {slot} needs "
                              f"{' or '.join(want)}", source, slot)
