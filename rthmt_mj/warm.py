"""`rthmt warm`: fill the on-disk caches a run's start-up would otherwise fill itself (issue 34:
a cold start to the first cycle was ~20 s, a warm one ~1 s).

What a cold process pays before its first 1 ms cycle is compiling: the rig's ST parsed by
blark and compiled (rthmt_mj/plc/cache.py), the FEM's and the water's numba kernels
(``@njit(cache=True)``), the force ring's filter design and the FEM's catenary start
(rthmt_mj/diskcache.py). Each is cached on disk under its own key, so one pass over the
shipped rig packages and loop scenarios fills them for every later process: every shipped
package's PLC compiled, and every shipped RTHMT scenario's loop built (its rig, PLC, FEM and
its kernels' first calls) and stepped for a few cycles. Nothing is written but the caches.

The first ``rthmt run`` of an install calls it in the background when its own run is done
(a marker in the cache folder says it has run for this install's versions;
``RTHMT_NO_WARM=1`` turns that off: the test suite sets it).
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

from .diskcache import cache_folder

# A few cycles of each loop: the PLC's first scans and the rig's first physics steps (the
# kernels the loop calls later, the FEM's step, are compiled by its warm_up at build time)
WARM_SECONDS = 0.02


def _marker_key() -> str:
    """This install's versions: a new release of any of them may need its caches again."""
    from importlib.metadata import version

    parts = [f"{name}={version(name)}" for name in ("rthmt_mj", "mujoco", "numba", "numpy",
                                                    "blark")]
    parts.append(f"python={sys.version_info.major}.{sys.version_info.minor}")
    parts.append(str(Path(__file__).resolve().parent))
    return ";".join(parts)


def marker_path() -> Path | None:
    folder = cache_folder("RTHMT_WARM_CACHE", "warm")
    if folder is None:
        return None
    import hashlib

    return folder / (hashlib.sha256(_marker_key().encode()).hexdigest()[:24] + ".json")


def is_warm() -> bool:
    path = marker_path()
    return path is None or path.is_file()


def items() -> list[str]:
    """What ``warm`` does, in order: ``plc:NAME`` (a shipped rig package's PLC compiled),
    ``run:NAME`` (a shipped RTHMT scenario's loop built and stepped) and ``kernel:NAME`` (the
    package's PLC on the compiled engine, its numba kernel)."""
    from .inputs import read_toml
    from .rig.package import RIGS_DIR
    from .shipped import SCENARIOS_DIR

    plcs = [f"plc:{p.parent.name}" for p in sorted(RIGS_DIR.glob("*/rig.toml"))]
    runs = [f"run:{p.stem}" for p in sorted(SCENARIOS_DIR.glob("*.toml"))
            if read_toml(p).get("kind", "") == "rthmt"]
    # the compiled engine's kernels (rthmt.plc_engine = "compiled") of the packages the
    # shipped loops run
    kernels = [f"kernel:{name}" for name in ("dry", "hull", "2dof")]
    return plcs + runs + kernels


def warm_one(item: str) -> None:
    """One of ``items()``."""
    kind, _, name = item.partition(":")
    if kind == "run":
        from .loop.hybrid import HybridRun
        from .scenario import load_scenario
        from .shipped import SCENARIOS_DIR

        s = load_scenario(SCENARIOS_DIR / f"{name}.toml",
                          [f"duration_s={WARM_SECONDS}", "reference.enabled=false"])
        HybridRun(s).run()
    elif kind in ("plc", "kernel"):  # kernel: the package's PLC on the compiled engine
        from .loop.plc_setup import package_plc
        from .rig.package import load_package, shipped

        package_plc(load_package(shipped(name)), 0.001,
                    engine="compiled" if kind == "kernel" else "interpreted")
    else:
        raise ValueError(f"not a warm item: {item!r} (plc:NAME, kernel:NAME or run:NAME)")


def warm(progress=None, only: list[str] | None = None) -> list[dict]:
    """Fill the caches (``only``: those items, else all and the install's marker written);
    ``progress(text)`` is told each step. Returns one row per step (what, CPU s, wall s)."""
    rows = []
    for item in only or items():
        c0, w0 = time.process_time(), time.perf_counter()
        warm_one(item)
        rows.append({"what": item, "cpu_s": round(time.process_time() - c0, 3),
                     "wall_s": round(time.perf_counter() - w0, 3)})
        if progress is not None:
            progress(f"{item}: {rows[-1]['cpu_s']:.2f} s CPU")
    path = marker_path()
    if path is not None and not only:
        try:
            path.parent.mkdir(parents=True, exist_ok=True)
            tmp = path.with_suffix(f".{os.getpid()}.tmp")
            tmp.write_text(json.dumps({"key": _marker_key(), "steps": rows}, indent=1))
            os.replace(tmp, path)
        except OSError:
            pass  # a read-only cache: the next run asks again
    return rows


def warm_in_background() -> Path | None:
    """Start ``rthmt warm`` as a detached, low-priority process unless this install is warm
    or RTHMT_NO_WARM is set; its log's path (None: not started)."""
    if os.environ.get("RTHMT_NO_WARM", "").strip() not in ("", "0") or is_warm():
        return None
    path = marker_path()
    log = path.with_suffix(".log")
    try:
        log.parent.mkdir(parents=True, exist_ok=True)
        out = open(log, "w")
    except OSError:
        return None
    cmd = [sys.executable, "-m", "rthmt_mj.cli", "warm"]
    if _which("nice"):  # after the user's own run, below whatever runs next
        cmd = ["nice", "-n", "10", *cmd]
    subprocess.Popen(cmd, stdout=out, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL,
                     start_new_session=True)
    out.close()
    return log


def _which(name: str) -> bool:
    import shutil

    return shutil.which(name) is not None
