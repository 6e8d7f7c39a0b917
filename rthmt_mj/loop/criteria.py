"""Evaluation criteria in the spirit of the virtual RTHS benchmark (Silva et al., 2020).

J1: delay (ms) between commanded and achieved spring force, peak of their cross-correlation.
J2: RMS force-tracking error over RMS command.  J3: peak error over peak command.
J4: RMS surge error against the numerical reference over the reference's RMS.
J5: peak surge error over the reference's peak.
"""
from __future__ import annotations

import math

import numpy as np

from ..experiments.metrics import lag_ms


def tracking(command: np.ndarray, achieved: np.ndarray, dt_s: float) -> dict:
    err = achieved - command
    cmd = command - command.mean()
    rms = float(np.sqrt(np.mean(command ** 2)))
    out = {"J2": float(np.sqrt(np.mean(err ** 2)) / rms) if rms > 0 else float("nan"),
           "J3": float(np.abs(err).max() / np.abs(command).max()) if np.abs(command).max() > 0
           else float("nan")}
    if len(cmd) > 500 and np.std(cmd) > 0:
        out["J1_ms"] = lag_ms(command, achieved, dt_s, max_lag_s=0.2)
    else:
        out["J1_ms"] = float("nan")
    return out


def response(surge: np.ndarray, reference: np.ndarray) -> dict:
    n = min(len(surge), len(reference))
    s, r = surge[:n], reference[:n]
    err = s - r
    rr = float(np.sqrt(np.mean(r ** 2)))
    return {"J4": float(np.sqrt(np.mean(err ** 2)) / rr) if rr > 0 else float("nan"),
            "J5": float(np.abs(err).max() / np.abs(r).max()) if np.abs(r).max() > 0
            else float("nan")}


def hold_lengths(values: np.ndarray) -> np.ndarray:
    """Lengths (in samples) of the runs of equal consecutive values."""
    change = np.flatnonzero(np.diff(values) != 0)
    if change.size < 2:
        return np.array([], dtype=int)
    return np.diff(change)


def damping_ratio(t_s: np.ndarray, x_m: np.ndarray, rest_m: float | None = None) -> float:
    """Equivalent damping ratio of a decay from its first overshoot, as for a second-order
    system: O = |first overshoot| / |release offset| about the equilibrium ``rest_m`` (default:
    the mean of the last fifth), zeta = -ln O / sqrt(pi^2 + ln^2 O). No overshoot reads as
    1.0: critically damped or more. The same measure is applied to the twin and to the
    reference. Under dry friction the carriage stops anywhere near the equilibrium, so the
    equilibrium, not the final position, is the right centre."""
    if len(x_m) < 10:
        return float("nan")
    final = float(np.mean(x_m[int(0.8 * len(x_m)):])) if rest_m is None else rest_m
    d = x_m - final
    d0 = d[0]
    if abs(d0) < 1e-6:
        return float("nan")
    crossed = np.flatnonzero(np.sign(d) != np.sign(d0))
    if crossed.size == 0:
        return 1.0
    after = d[crossed[0]:]
    # the overshoot: the largest excursion past the rest before the next crossing back
    back = np.flatnonzero(np.sign(after) == np.sign(d0))
    seg = after[: back[0]] if back.size else after
    overshoot = float(np.abs(seg).max()) / abs(d0)
    if overshoot <= 0:
        return 1.0
    ln = math.log(min(overshoot, 1.0))
    return -ln / math.sqrt(math.pi ** 2 + ln ** 2)
