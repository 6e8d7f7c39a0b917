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

import tomllib
from dataclasses import dataclass
from pathlib import Path

from ..errors import ConfigError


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
    if path is None:
        return Symbols()
    path = Path(path)
    try:
        table = tomllib.loads(path.read_text())
    except FileNotFoundError:
        raise ConfigError("symbol file not found", str(path)) from None
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"TOML syntax error: {exc}", str(path)) from None
    known = Symbols.__dataclass_fields__
    for key, value in table.items():
        if key not in known:
            raise ConfigError(f"unknown key (known: {', '.join(known)})", str(path), key)
        if key == "safe_force_n":
            if not isinstance(value, (int, float)) or isinstance(value, bool):
                raise ConfigError("expected a number", str(path), key)
        elif not isinstance(value, str):
            raise ConfigError("expected a symbol name", str(path), key)
    return Symbols(**table)
