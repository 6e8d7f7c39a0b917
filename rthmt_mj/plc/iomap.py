"""I/O mapping: which twin signal each ``AT %I*`` / ``%Q*`` variable is linked to, as TwinCAT
links process-image variables to terminals. A TOML file:

    [inputs]                      # %I*: twin -> PLC, copied before each scan
    "DriveCommandsLeft.wStatusWord1" = "wStatusWord1"
    [outputs]                     # %Q*: PLC -> twin, copied after each scan
    "DriveCommandsLeft.wCtrlWord1" = "ctrl_word_left"
    [safe]                        # value of an output while the PLC is stopped (default 0)
    ctrl_word_left = 0
"""
from __future__ import annotations

import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from .errors import PLCCompileError


@dataclass
class IOMap:
    inputs: dict[str, str] = field(default_factory=dict)  # PLC symbol -> twin signal
    outputs: dict[str, str] = field(default_factory=dict)
    safe: dict[str, object] = field(default_factory=dict)  # twin signal -> safe value
    source: str = "<iomap>"


def load_iomap(path: str | Path) -> IOMap:
    path = Path(path)
    try:
        table = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise PLCCompileError("I/O mapping file not found", str(path)) from None
    except tomllib.TOMLDecodeError as exc:
        raise PLCCompileError(f"TOML syntax error: {exc}", str(path)) from None
    for key in table:
        if key not in ("inputs", "outputs", "safe"):
            raise PLCCompileError(f"unknown section [{key}] (expected inputs, outputs, safe)",
                                  str(path))
    for section in ("inputs", "outputs"):
        for sym, sig in table.get(section, {}).items():
            if not isinstance(sig, str):
                raise PLCCompileError(f"[{section}] '{sym}' must map to a signal name", str(path))
    return IOMap(dict(table.get("inputs", {})), dict(table.get("outputs", {})),
                 dict(table.get("safe", {})), str(path))
