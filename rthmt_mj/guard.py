"""What a run is guarded by: numpy and MuJoCo warnings caught (never printed raw), SIGTERM
turned into an exception so a run stops as on SIGINT, one-line messages of exceptions.

    caught = RunGuard()
    with caught:
        ...                      # numpy RuntimeWarnings, MuJoCo warnings recorded
    caught.warnings()            # ["numpy: overflow encountered in multiply (x12)", ...]

MuJoCo's own warning handler prints to stderr and writes MUJOCO_LOG.TXT in the working
folder; the guard replaces it for the run (the rig still sees each warning through
``data.warning`` and raises PhysicsWarning, rthmt_mj.rig.model).
"""
from __future__ import annotations

import signal
import threading
import traceback
import warnings
from collections import Counter
from pathlib import Path

MAX_WARNINGS = 20  # distinct warning lines kept in summary.json


class Terminated(BaseException):
    """SIGTERM during a guarded run (handled as an interrupt). A BaseException, as
    KeyboardInterrupt is: an ``except Exception`` on the way (a cache that rebuilds what it
    cannot read, say) must not swallow it and let the run go on to exit 0."""


def one_line(exc: BaseException) -> str:
    text = " ".join(str(exc).split()) or "(no message)"
    return f"{type(exc).__name__}: {text}"[:500]


def format_exception(exc: BaseException) -> str:
    return "".join(traceback.format_exception(type(exc), exc, exc.__traceback__))


class RunGuard:
    def __init__(self):
        self._counts: Counter = Counter()
        self._catch = None
        self._old_mj = None
        self._old_term = None

    def _mujoco(self, message: str) -> None:
        self._counts["MuJoCo: " + " ".join(str(message).split())] += 1

    def __enter__(self) -> "RunGuard":
        self._catch = warnings.catch_warnings(record=True)
        self._log = self._catch.__enter__()
        warnings.simplefilter("always")
        try:
            import mujoco

            self._old_mj = mujoco.get_mju_user_warning()
            mujoco.set_mju_user_warning(self._mujoco)
        except (ImportError, AttributeError):  # an older MuJoCo: its handler stays
            self._old_mj = None
        if threading.current_thread() is threading.main_thread():
            def _term(*_):
                raise Terminated()

            self._old_term = signal.signal(signal.SIGTERM, _term)
        return self

    def __exit__(self, *exc) -> bool:
        if self._old_term is not None:
            signal.signal(signal.SIGTERM, self._old_term)
        try:
            import mujoco

            mujoco.set_mju_user_warning(self._old_mj)
        except (ImportError, AttributeError, TypeError):
            pass
        for w in self._log:
            self._counts[f"{w.category.__name__}: {' '.join(str(w.message).split())}"] += 1
        self._catch.__exit__(*exc)
        return False

    def warnings(self) -> list[str]:
        out = [f"{text} (x{n})" if n > 1 else text
               for text, n in self._counts.most_common(MAX_WARNINGS)]
        if len(self._counts) > MAX_WARNINGS:
            out.append(f"... and {len(self._counts) - MAX_WARNINGS} other warnings")
        return out


def tidy_timeseries(folder: Path) -> None:
    """A run stopped before its first part leaves no empty timeseries/ (readers fail on it)."""
    folder = Path(folder)
    import shutil

    # the first part's staging folder of a writer stopped mid-write (record/timeseries.py)
    shutil.rmtree(folder.with_name(f".{folder.name}.tmp"), ignore_errors=True)
    if folder.is_dir() and not any(folder.glob("part-*.parquet")):
        for tmp in folder.glob("*.tmp"):
            tmp.unlink()
        try:
            folder.rmdir()
        except OSError:
            pass
