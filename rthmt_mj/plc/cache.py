"""On-disk cache of compiled PLC projects, so that a second process does not parse and compile
the same sources again (blark's Earley parser takes seconds for the rig's programs).

Key: SHA-256 of the compiler's version (the bytes of this package's modules but flat*.py, the
compiled path that reads the generated module and never changes it; blark's and
Python's versions) and of every source's file name and content, not its folder: a copy of the
sources elsewhere (``rthmt rig new``, a package copied to check it) is a hit. An entry holds the
generated Python source, its line origins, the marshalled code object and the project's symbol
tables (POUs, variables, globals), without blark's syntax tree, so a cache hit does not import
blark. The sources' paths in the origins and symbol tables are stored as their index in the
source list and read back as the paths of the sources being loaded (errors name those files).

Where: $RTHMT_PLC_CACHE if set ('off' disables it), else $XDG_CACHE_HOME/rthmt_mj/plc, else
~/.cache/rthmt_mj/plc. A damaged or unreadable entry is ignored and rebuilt; writes are atomic
(a temporary file renamed into place); the folder keeps the newest MAX_ENTRIES entries.
"""
from __future__ import annotations

import copy
import hashlib
import marshal
import os
import pickle
import sys
import tempfile
from functools import lru_cache
from pathlib import Path

# The newest uses kept. 1024, not 64 (2026-12-17): the test suite compiles more than 64 small
# programs of its own, and at 64 they pushed the rigs' programs (15-20 s of CPU each to
# compile) out of the cache in every run, so later runs compiled those again. Entries are
# 2-170 kB: about 10 MB at the limit.
MAX_ENTRIES = 1024
FORMAT = 2  # 2: source paths by index, the key without folders


def cache_dir() -> Path | None:
    env = os.environ.get("RTHMT_PLC_CACHE")
    if env is not None:
        return None if env.strip().lower() in ("", "off", "0", "no") else Path(env)
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "rthmt_mj" / "plc"


@lru_cache(maxsize=1)
def compiler_version() -> str:
    h = hashlib.sha256(f"{FORMAT}|{sys.version}|".encode())
    try:
        from importlib.metadata import version
        h.update(version("blark").encode())
    except Exception:  # noqa: BLE001 - no metadata: the package's own bytes still key it
        pass
    for path in sorted(Path(__file__).parent.glob("*.py")):
        if path.name.startswith("flat"):  # the compiled path reads the module, never makes it
            continue
        h.update(path.name.encode())
        h.update(path.read_bytes())
    return h.hexdigest()


def source_key(paths) -> str:
    h = hashlib.sha256(compiler_version().encode())
    for p in paths:
        h.update(b"\0" + Path(p).name.encode() + b"\0")
        h.update(Path(p).read_bytes())
    return h.hexdigest()


def _path_forms(paths) -> list[str]:
    """The strings a compile may hold for the sources: each as given and resolved."""
    return [form for p in paths for form in (str(p), str(Path(p).resolve()))]


class _Pickler(pickle.Pickler):
    def __init__(self, fh, paths):
        super().__init__(fh, protocol=pickle.HIGHEST_PROTOCOL)
        self.index = {}
        for i, form in enumerate(_path_forms(paths)):
            self.index.setdefault(form, i)

    def persistent_id(self, obj):
        return ("source", self.index[obj]) if type(obj) is str and obj in self.index else None


class _Unpickler(pickle.Unpickler):
    def __init__(self, fh, paths):
        super().__init__(fh)
        self.forms = _path_forms(paths)

    def persistent_load(self, pid):
        kind, i = pid
        if kind != "source" or not 0 <= i < len(self.forms):
            raise pickle.UnpicklingError(f"unknown persistent id {pid!r}")
        return self.forms[i]


def strip(compiler):
    """A copy of the project's symbol tables without blark nodes (picklable, small)."""
    from .model import ProjectSymbols

    lite = ProjectSymbols(**{k: getattr(compiler, k) for k in ProjectSymbols.KEEP
                             if hasattr(compiler, k)})
    lite.pous = {}
    for name, pou in compiler.pous.items():
        p = copy.copy(pou)
        p.unit = p.decl = p.body_unit = None
        p.body = []
        p.methods = {}
        p.vars = {k: copy.copy(v) for k, v in pou.vars.items()}
        for v in p.vars.values():
            v.init = None
        lite.pous[name] = p
    lite.globals = {k: copy.copy(v) for k, v in compiler.globals.items()}
    for v in lite.globals.values():
        v.init = None
    return lite


def load(key: str, paths=()):
    """The entry stored under ``key``, its source paths read back as ``paths`` (the sources
    being compiled, in the order source_key was given them), or None."""
    folder = cache_dir()
    if folder is None:
        return None
    path = folder / f"{key}.pkl"
    try:
        with open(path, "rb") as fh:
            entry = _Unpickler(fh, paths).load()
        if entry.get("key") != key:
            return None
        entry["code"] = marshal.loads(entry["code"])
        os.utime(path)  # newest use: kept by the pruning
        return entry
    except Exception:  # noqa: BLE001 - missing, damaged or foreign entries are rebuilt
        return None


def store(key: str, source: str, origin, code, compiler, paths=()) -> None:
    """``paths``: the sources, in source_key's order; stored by index (see load)."""
    folder = cache_dir()
    if folder is None or any(form in source for form in _path_forms(paths)):
        return  # a path inside the generated code itself could not be read back as another
    try:
        folder.mkdir(parents=True, exist_ok=True)
        entry = {"key": key, "source": source, "origin": origin, "code": marshal.dumps(code),
                 "compiler": strip(compiler)}
        fd, tmp = tempfile.mkstemp(dir=folder, suffix=".tmp")
        with os.fdopen(fd, "wb") as fh:
            _Pickler(fh, paths).dump(entry)
        os.replace(tmp, folder / f"{key}.pkl")
        entries = sorted(folder.glob("*.pkl"), key=lambda p: p.stat().st_mtime, reverse=True)
        for old in entries[MAX_ENTRIES:]:
            old.unlink(missing_ok=True)
    except Exception:  # noqa: BLE001 - a read-only or full disk only costs the next start-up
        try:
            os.unlink(tmp)  # type: ignore[possibly-undefined]
        except Exception:  # noqa: BLE001
            pass
