"""Evaluation criteria as the virtual RTHS benchmark defines them (Silva et al., 2020).

The *desired* force is the mooring force for the carriage's actual motion: after the run a
fresh FEM is driven along the recorded surge (rthmt_mj.loop.reference.desired_force). The
*achieved* force is what the rig measures: the force rings combined as SurgeForce combines
them (the right ring less the environmental drive's share, less the left ring). Over one
window (after the start ramp, up to a trip):

* J1 (ms): the lag of achieved behind desired at the peak of their cross-correlation,
  searched from -200 to +200 ms: a lead reads negative; no peak inside the window reads None;
* J2 (%): std(achieved - desired) / std(desired);
* J3 (%): max |achieved - desired| / max |desired|;
* J4 (%): std(surge - reference) / std(reference), the numerical reference's surge;
* J5 (%): max |surge - reference| / max |reference| (surge from the encoder's zero).

No signal is shifted, filtered or chosen for a compensator: a compensator shows its worth on
these numbers or not at all. The PLC's command against the springs' force (what the loop
tracked before this benchmark) is kept as a diagnostic, ``command_spring_*``.
"""
from __future__ import annotations

import math

import numpy as np

from .dry_metrics import lag_ms

KEYS = ("J1_ms", "J2_pct", "J3_pct", "J4_pct", "J5_pct")
MAX_LAG_S = 0.2  # J1's search window, both ways: ten times the thesis' 8-20 ms loop delays


def _lag(desired: np.ndarray, achieved: np.ndarray, dt_s: float) -> float | None:
    if len(desired) < 2 * int(round(MAX_LAG_S / dt_s)) + 10 or np.std(desired) == 0:
        return None
    lag = lag_ms(desired, achieved, dt_s, max_lag_s=MAX_LAG_S)
    return None if math.isnan(lag) else lag


def tracking(desired: np.ndarray, achieved: np.ndarray, dt_s: float) -> dict:
    """J1 (ms), J2 and J3 (%) of ``achieved`` against ``desired`` (same samples)."""
    err = achieved - desired
    sd = float(np.std(desired))
    peak = float(np.abs(desired).max()) if len(desired) else 0.0
    return {"J1_ms": _lag(desired, achieved, dt_s),
            "J2_pct": 100.0 * float(np.std(err)) / sd if sd > 0 else None,
            "J3_pct": 100.0 * float(np.abs(err).max()) / peak if peak > 0 else None}


def lag_parts(desired, command, spring, ring, dt_s: float) -> dict:
    """J1 split along the chain: desired -> command (the link and the FEM's view of the
    surge), command -> springs' force (the mooring actuation), springs -> rings (the rings'
    filter and sampling). Each part is the growth of the lag behind the desired force from one
    signal of the chain to the next (lag(desired, command), lag(desired, spring) -
    lag(desired, command), J1 - lag(desired, spring)), so the parts add up to J1. A part is
    negative where a stage advances the force (the cable and force concepts: their set point
    subtracts the environmental spring's force as its MX840 ring reads it, 21 ms late, and
    that error is in phase with the floater's velocity, ahead of the desired force).

    Lags between neighbours (lag(command, spring)) do not add up: the cross-correlation's peak
    is a delay only where one signal is a delayed copy of the other, and a stage that adds a
    term of its own (that velocity term) is not a delay."""
    to_command = _lag(desired, command, dt_s)
    to_spring = _lag(desired, spring, dt_s)
    to_ring = _lag(desired, ring, dt_s)
    if None in (to_command, to_spring, to_ring):
        return {"desired_to_command": to_command, "command_to_spring": None,
                "spring_to_ring": None}
    return {"desired_to_command": to_command, "command_to_spring": to_spring - to_command,
            "spring_to_ring": to_ring - to_spring}


def command_spring_diagnostics(command: np.ndarray, spring: np.ndarray, dt_s: float) -> dict:
    """The PLC's force command (the FEM's force as it arrived) against the springs' force on
    the carriage: how well the mooring drive follows its command, link delay excluded. A
    diagnostic, not a benchmark criterion: the command is not the desired force."""
    err = spring - command
    rms = float(np.sqrt(np.mean(command ** 2)))
    peak = float(np.abs(command).max()) if len(command) else 0.0
    return {"command_spring_lag_ms": _lag(command, spring, dt_s),
            "command_spring_rms_error_ratio": float(np.sqrt(np.mean(err ** 2))) / rms
            if rms > 0 else None,
            "command_spring_peak_error_ratio": float(np.abs(err).max()) / peak
            if peak > 0 else None}


def response(surge: np.ndarray, reference: np.ndarray) -> dict:
    """J4 and J5 (%) of the surge against the numerical reference (same samples)."""
    n = min(len(surge), len(reference))
    s, r = surge[:n], reference[:n]
    err = s - r
    sd = float(np.std(r))
    peak = float(np.abs(r).max()) if n else 0.0
    return {"J4_pct": 100.0 * float(np.std(err)) / sd if sd > 0 else None,
            "J5_pct": 100.0 * float(np.abs(err).max()) / peak if peak > 0 else None}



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
