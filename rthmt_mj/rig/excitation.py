"""A force input per coupled degree of freedom (issue 37): the scenario's ``[[rthmt.inputs]]``
excite any axis of a rig without a wave maker, a force on the floater along the DOF's axis as
the decay's hand puts its grip there (rthmt_mj/loop/hybrid.py), recorded per DOF
(``input_force_<a>_n``), and the numerical reference (rthmt_mj/loop/reference.py) is driven by
the same force.

Each input names its DOF (surge, sway, heave) and its kind:

    sine   amplitude_n sin(2 pi frequency_hz (t - start_s)), its amplitude ramped up over
           ramp_s by a half cosine
    step   amplitude_n from start_s on
    file   a CSV file of two columns, time from start_s (s) and force (N), linearly
           interpolated; zero before its first time and after its last

From ``start_s`` (the run's clock, s; at or after rthmt.run_s, when the floater is coupled)
up to ``end_s``. Two inputs on one DOF add.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..config import field, non_negative, one_of
from ..inputs import InputError, number, read_text


def _finite_positive(value) -> str | None:
    return None if value > 0 else "must be > 0"


@dataclass(frozen=True)
class InputConfig:
    dof: str = field("", doc="the coupled DOF it pushes: surge, sway, heave [choice]")
    kind: str = field("sine", check=one_of("sine", "step", "file"), doc="sine | step | file")
    amplitude_n: float = field(0.0, doc="the sine's amplitude, the step's height (N) [choice]")
    frequency_hz: float = field(1.0, check=_finite_positive, doc="the sine's (Hz) [choice]")
    start_s: float = field(0.0, check=non_negative, doc="when it starts (s) [choice]")
    end_s: float = field(math.inf, check=_finite_positive, doc="when it stops (s) [choice]")
    ramp_s: float = field(0.0, check=non_negative, doc="the sine's ramp-up (s) [choice]")
    # a CSV file (kind = "file"): against the scenario file's folder, made absolute on load
    file: str = field("", doc="kind file: CSV of t_s, force_n [choice]")


def read_force_file(path: str) -> tuple[np.ndarray, np.ndarray]:
    """(times, forces) of a force file: two comma-separated numbers a line, times rising;
    blank lines, '#' comments and one header line of words are skipped."""
    text = read_text(path, "force file")
    t, f = [], []
    for i, line in enumerate(text.splitlines(), 1):
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        cells = [c.strip() for c in line.split(",")]
        if not t and not f and not any(ch.isdigit() for ch in cells[0]):
            continue  # the header
        if len(cells) != 2:
            raise InputError(f"expected two columns (t_s, force_n), got {len(cells)}", path,
                             line=i)
        ti = number(_float(cells[0]), path, "t_s", line=i)
        if t and ti <= t[-1]:
            raise InputError(f"times must rise, {ti:g} s after {t[-1]:g} s", path, "t_s", line=i)
        t.append(ti)
        f.append(number(_float(cells[1]), path, "force_n", line=i, low=-1e6, high=1e6))
    if len(t) < 2:
        raise InputError("a force file needs at least two rows", path)
    return np.array(t), np.array(f)


def _float(text: str):
    try:
        return float(text)
    except ValueError:
        return text  # refused by number() with the cell named


class AxisInput:
    """The force of one [[rthmt.inputs]] entry over time (``force(t)``, ``series(t)``)."""

    def __init__(self, c: InputConfig):
        self.c = c
        self.file = read_force_file(c.file) if c.kind == "file" else None

    def series(self, t_s: np.ndarray) -> np.ndarray:
        c = self.c
        t = np.asarray(t_s, float)
        tau = t - c.start_s
        on = (tau >= 0.0) & (t < c.end_s)
        if c.kind == "sine":
            ramp = (np.clip(tau / c.ramp_s, 0.0, 1.0) if c.ramp_s > 0 else np.ones_like(tau))
            ramp = 0.5 * (1.0 - np.cos(math.pi * ramp)) if c.ramp_s > 0 else ramp
            f = c.amplitude_n * ramp * np.sin(2 * math.pi * c.frequency_hz * tau)
        elif c.kind == "step":
            f = np.full_like(tau, c.amplitude_n)
        else:
            ft, ff = self.file
            f = np.interp(tau, ft, ff, left=0.0, right=0.0)
        return np.where(on, f, 0.0)

    def force(self, t_s: float) -> float:
        return float(self.series(np.array([t_s]))[0])


def dof_inputs(s, package) -> list:
    """Per coupled DOF of ``package`` (its [[coupled]] order) the list of its AxisInputs."""
    from .limits import dof_name

    names = [dof_name(c) for c in package.coupled]
    out = [[] for _ in names]
    for c in s.rthmt.inputs:
        out[names.index(c.dof)].append(AxisInput(c))
    return out


def dof_input_series(s, package, t_s: np.ndarray) -> np.ndarray:
    """The inputs' force (N) per coupled DOF at the times ``t_s``: (len(t_s), N)."""
    out = np.zeros((len(t_s), len(package.coupled)))
    for j, inputs in enumerate(dof_inputs(s, package)):
        for i in inputs:
            out[:, j] += i.series(t_s)
    return out


def resolve_files(table: dict, folder: Path) -> None:
    """Each [[rthmt.inputs]] file made absolute against ``folder`` (the scenario's)."""
    r = table.get("rthmt")
    if not isinstance(r, dict) or not isinstance(r.get("inputs"), list):
        return
    for entry in r["inputs"]:
        if isinstance(entry, dict) and isinstance(entry.get("file"), str) and entry["file"]:
            entry["file"] = str((folder / entry["file"]).resolve())
