"""Seconds since this process started, for the start-up benchmark (`rthmt bench rthmt`).

On Linux the kernel's start time of the process (/proc/self/stat field 22, in clock ticks
since boot, 10 ms resolution) against CLOCK_BOOTTIME: it includes the interpreter's own
start and every import. Elsewhere (or if /proc is unreadable) the time since this module
was first imported, which misses the interpreter's start-up and the imports before it;
``PROCESS_CLOCK`` says which one a number came from.
"""
from __future__ import annotations

import os
import time

_IMPORTED = time.perf_counter()


def _kernel_start_s() -> float | None:
    try:
        with open("/proc/self/stat", "rb") as f:
            stat = f.read().decode()
        fields = stat[stat.rindex(")") + 2:].split()  # the command name may hold spaces
        ticks = int(fields[19])  # field 22 counted from 1; fields[0] is field 3
        return ticks / os.sysconf("SC_CLK_TCK")
    except (OSError, ValueError, IndexError, AttributeError):
        return None


_START_S = _kernel_start_s()
PROCESS_CLOCK = "kernel_start" if _START_S is not None and hasattr(time, "CLOCK_BOOTTIME") \
    else "rthmt_import"


def process_age_s() -> float:
    """Seconds since the process started (see PROCESS_CLOCK for the reference)."""
    if PROCESS_CLOCK == "kernel_start":
        return time.clock_gettime(time.CLOCK_BOOTTIME) - _START_S
    return time.perf_counter() - _IMPORTED
