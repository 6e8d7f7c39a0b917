"""Small computed results kept on disk between processes, keyed on everything they are
computed from (issue 22: what a run's start-up paid for the force ring's filter design and the
catenary start of the FEM's statics was importing scipy.signal and scipy.optimize, about 1 s
and 0.5 s; the computations themselves take microseconds).

Values are JSON (floats written by repr, read back bit for bit). A missing, damaged or
unwritable entry only costs the computation: it is done again (and rewritten when it can be).
"""
from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path
from typing import Callable


def cache_folder(env_var: str, name: str) -> Path | None:
    """$env_var if set ('', 'off', '0', 'no' turn the cache off), else
    $XDG_CACHE_HOME/rthmt_mj/NAME, else ~/.cache/rthmt_mj/NAME."""
    env = os.environ.get(env_var)
    if env is not None:
        return None if env.strip().lower() in ("", "off", "0", "no") else Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "rthmt_mj" / name


def cached(folder: Path | None, key: str, compute: Callable[[], object]):
    """``compute()``'s JSON-able result, read from ``folder`` when a previous process stored it
    under ``key`` (the file holds the key too: a hash collision or a damaged file is a miss)."""
    if folder is None:
        return compute()
    name = key if len(key) <= 120 and "/" not in key else \
        hashlib.sha256(key.encode()).hexdigest()
    path = folder / f"{name}.json"
    try:
        entry = json.loads(path.read_text())
        if isinstance(entry, dict) and entry.get("key") == key and "value" in entry:
            return entry["value"]
    except (OSError, ValueError):
        pass  # absent or damaged: computed again and rewritten
    value = compute()
    try:
        folder.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(json.dumps({"key": key, "value": value}))
        os.replace(tmp, path)  # atomic: a reader sees no half-written file
    except OSError:
        pass  # a read-only cache costs only the computation
    return value
