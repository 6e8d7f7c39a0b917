"""Comparing a run's numbers with a recorded regression baseline (tests/reference/
make_shipped_baseline.py, make_loop_fingerprint.py): what a refactor must not move.

Two modes. The default, in the suite, compares with a tolerance that means something
physical. The loop is a sampled system with quantizers (the encoder's 1 um count, the link's
8 ms samples, thresholds in the ST): a round-off by which two releases of MuJoCo, numpy or
scipy differ (2e-9 relative between mujoco 4.1 and 4.2, issue 28) can move an event, a count's
flip or a threshold's crossing, by one PLC cycle, and the loop then carries it on. So a
recorded signal's statistic may move by what the signal does in one cycle (its largest change
between two successive rows, recorded with the reference as ``max_step``), plus 1e-6 of its
range (SIGNAL_REL: the encoder's 1 um count is 1.25e-6 of the +-0.4 m surge range, below what
the rig measures; the floor for a signal that never changes); a summary number by one unit of
the last digit the summary keeps, its own resolution. A change of the physics moves a signal
by more than a cycle's step (a 1 % spring stiffness moves the 0.2 m surge amplitude by 2 mm,
the carriage's largest step in a cycle is 0.17 mm). ``exact=True`` is the developer's
bit-identical check of a refactor, run on one machine before and after a change
(`python -m studies.make_shipped_baseline --check --exact`,
`python -m studies.make_loop_fingerprint --check --exact`), never in the suite."""
from __future__ import annotations

import math
import re

# 1e-6 of a signal's range: the carriage encoder's 1 um count [RIG_FACTS: LM10, 1 um] is
# 1.25e-6 of the +-0.4 m surge range, so a change below this is below what the rig measures
SIGNAL_REL = 1e-6
NUMBER = re.compile(r"[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?")


def resolution(value: float) -> float:
    """One unit of the last digit ``value`` was written with (its repr's decimals): the
    summary rounds its metrics, so a round-off can move one by that much."""
    text = repr(float(value))
    if "e" in text or "E" in text:
        mantissa, exp = text.lower().split("e")
        decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
        return 10.0 ** (int(exp) - decimals)
    decimals = len(text.split(".")[1]) if "." in text else 0
    return 10.0 ** -decimals


def number_close(new: float, old: float, scale: float = 0.0, step: float = 0.0,
                 exact: bool = False) -> bool:
    """``new`` equal to ``old`` within ``step`` (the signal's largest change in one cycle)
    plus SIGNAL_REL of ``scale`` (its range; at least |old|); a summary number (no scale)
    within the resolution ``old`` was written with."""
    if exact:
        return new == old
    if scale == 0.0 and step == 0.0:
        tol = max(SIGNAL_REL * abs(old), resolution(old) * (1.0 + 1e-9))  # + its binary round-off
    else:
        tol = step + SIGNAL_REL * max(scale, abs(old))
    return math.isclose(new, old, rel_tol=0.0, abs_tol=tol)


def max_step(values) -> float:
    """The largest change between two successive finite values (one cycle's motion)."""
    finite = [v for v in values if math.isfinite(v)]
    return max((abs(b - a) for a, b in zip(finite, finite[1:])), default=0.0)


def summary_close(new, old, exact: bool = False) -> bool:
    """A summary value (number, text, list, table) equal to ``old`` as above: numbers within
    their resolution, a text's numbers so too and its words exactly, the rest exactly."""
    if isinstance(old, bool) or isinstance(new, bool) or old is None or new is None:
        return new == old
    if isinstance(old, (int, float)) and isinstance(new, (int, float)):
        if isinstance(old, int) and isinstance(new, int):
            return new == old  # counts (steps, rows, cycles) are exact
        return number_close(float(new), float(old), exact=exact)
    if isinstance(old, str) and isinstance(new, str):
        if exact or NUMBER.sub("#", old) != NUMBER.sub("#", new):
            return new == old
        a, b = NUMBER.findall(new), NUMBER.findall(old)
        return all(number_close(float(x), float(y)) for x, y in zip(a, b))
    if isinstance(old, list) and isinstance(new, list):
        return len(new) == len(old) and all(summary_close(a, b, exact) for a, b in zip(new, old))
    if isinstance(old, dict) and isinstance(new, dict):
        return set(new) == set(old) and all(summary_close(new[k], old[k], exact) for k in old)
    return new == old
