"""Evaluation criteria in the spirit of the virtual RTHS benchmark (Silva et al., 2020).

J1: delay (ms) between commanded and achieved spring force, peak of their cross-correlation.
J2: RMS force-tracking error over RMS command.  J3: peak error over peak command.
J4: RMS surge error against the numerical reference over the reference's RMS.
J5: peak surge error over the reference's peak.
"""
from __future__ import annotations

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


def damping_ratio(t_s: np.ndarray, x_m: np.ndarray, n_extremes: int = 4) -> float:
    """Equivalent damping ratio of a decay from its first successive extremes (about the
    mean of its last quarter): the logarithmic decrement per half cycle d gives
    zeta = d / sqrt(pi^2 + d^2)."""
    from ..experiments.metrics import turning_points

    if len(x_m) < 10:
        return float("nan")
    centre = float(np.mean(x_m[int(0.75 * len(x_m)):]))
    _, ext = turning_points(t_s, x_m, eps_m=2e-6)
    ext = np.concatenate([[x_m[0]], ext])
    amp = np.abs(ext - centre)[:n_extremes]
    amp = amp[amp > 1e-4]
    if len(amp) < 2:
        return float("nan")
    dec = float(np.mean(np.log(amp[:-1] / amp[1:])))
    return dec / float(np.sqrt(np.pi ** 2 + dec ** 2))
