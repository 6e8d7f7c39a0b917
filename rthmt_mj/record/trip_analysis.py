"""What made a run trip, read from its own time series (issue 13 item 8).

A trip is put in one of four classes, each with the numbers that show it:

* ``link or FEM fault`` -- the PLC tripped on its link (fault flag, watchdog, a NaN), or the
  FEM failed: the cause and the FEM's message;
* ``set-point jump`` -- a drive's set point moved more in one PLC cycle than the drive can
  follow (``jump_m``), shortly before the trip: the step, when and which drive;
* ``growing oscillation`` -- the force command oscillates and its swing grows in the seconds
  before the trip: the frequency, the growth rate, the swing at the start and the end;
* ``quasi-static stroke`` -- none of these: the tripping quantity walked to its limit: the
  stroke against the limit and how long it took from half-way;
* ``stability guard`` -- the PLC's energy-based guard (MAIN.fbGuard, trip cause 10) tripped
  before any limit: the oscillation it caught (frequency, growth, swing) and how far the
  mooring drive's set point still was from its software limit.

Every threshold is a keyword with its choice beside it.
"""
from __future__ import annotations

import math

import numpy as np

LINK_WORDS = ("link", "watchdog", "NaN", "FEM")


def _limit_of(cause: str, scenario: dict) -> tuple[str, str, float] | None:
    """(column, what, limit in m) of the quantity that tripped, from the trip cause."""
    drive, rig = scenario.get("drive", {}), scenario.get("rig", {})
    if "left drive" in cause:
        col = "target_left_m" if "set point" in cause else "drive_left_m"
        return col, "mooring drive " + ("set point" if "set point" in cause else "position"), \
            float(drive.get("software_limit_left_m", 0.4))
    if "right drive" in cause:
        col = "target_right_m" if "set point" in cause else "drive_right_m"
        return col, "environmental drive " + ("set point" if "set point" in cause else "position"), \
            float(drive.get("software_limit_right_m", 0.35))
    if "surge" in cause:
        # the surge's own stroke limit where the scenario gives one (rthmt_mj/rig/limits.py;
        # a package's [[coupled]] stroke_limit_m is not in the scenario: the shipped 1-DOF
        # packages set none), else the rig-wide one
        own = ((rig.get("coupled") or {}).get("surge") or {}).get("stroke_limit_m")
        return "surge_m", "carriage surge", float(own if own is not None else
                                                  rig.get("surge_limit_m", 0.4))
    return None


def _oscillation(t: np.ndarray, x: np.ndarray, min_hz: float, max_hz: float):
    """Dominant frequency (Hz) of x without its slow part, and the exponential growth rate
    (1/s) of its swing fitted over the peaks; (nan, nan, ...) if it does not oscillate."""
    dt = float(np.median(np.diff(t)))
    n_slow = max(3, int(round(1.0 / (min_hz * dt))))  # moving mean over one slowest period
    kernel = np.ones(n_slow) / n_slow
    slow = np.convolve(np.pad(x, (n_slow // 2, n_slow - 1 - n_slow // 2), mode="edge"),
                       kernel, mode="valid")
    fast = x - slow
    spec = np.abs(np.fft.rfft(fast * np.hanning(len(fast))))
    freqs = np.fft.rfftfreq(len(fast), dt)
    band = (freqs >= min_hz) & (freqs <= max_hz)
    if not band.any() or not np.any(fast):
        return math.nan, math.nan, 0.0, 0.0
    f = float(freqs[band][np.argmax(spec[band])])
    # swing per period: max |fast| over each period, fitted log-linearly
    n_per = max(2, int(round(1.0 / (f * dt))))
    k = len(fast) // n_per
    if k < 3:
        return f, math.nan, 0.0, 0.0
    amp = np.abs(fast[len(fast) - k * n_per:]).reshape(k, n_per).max(axis=1)
    tc = t[len(fast) - k * n_per:].reshape(k, n_per).mean(axis=1)
    # the growth is fitted where the swing is above the quiet before it [choice: 5 % of its
    # largest], so the noise floor before the waves does not set the rate
    ok = amp > 0.05 * amp.max()
    if ok.sum() < 3:
        return f, math.nan, 0.0, 0.0
    growth = float(np.polyfit(tc[ok], np.log(amp[ok]), 1)[0])
    first = int(np.argmax(ok))
    return f, growth, float(amp[first]), float(amp[-1])


def classify_trip(data: dict, trip_time_s: float, trip_cause: str, scenario: dict,
                  fem_error: str | None = None, start_s: float = 0.0, window_s: float = 3.0,
                  jump_m: float = 0.005, jump_window_s: float = 0.2, min_hz: float = 1.0,
                  max_hz: float = 50.0, growth_per_s: float = 0.3,
                  swing_share: float = 0.5, jump_factor: float = 5.0) -> dict:
    """``data``: the run's columns (t_s, surge_m, force_command_n, target_left_m, ...);
    ``start_s``: when the loop closed (runRTHMT), the window starts no earlier.

    ``window_s`` [choice: 3 s, several periods of the 5 s sine's harmonics and of a 1-10 Hz
    loop oscillation]; ``min_hz`` [choice: 1 Hz, above the 0.2 Hz waves]; ``jump_m`` [choice: 5 mm in one cycle, 2.5 times the 2 mm a drive at
    its 2 m/s velocity limit moves in 1 ms]; ``growth_per_s`` [choice: the swing doubles in
    about 2 s or faster].
    """
    cause = trip_cause or ""
    out = {"trip_time_s": trip_time_s, "trip_cause": cause}
    if fem_error or any(w in cause for w in LINK_WORDS):
        out["kind"] = "link or FEM fault"
        out["text"] = f"link or FEM fault: {cause}" + (f" ({fem_error})" if fem_error else "")
        return out
    t = np.asarray(data["t_s"])
    i1 = int(np.searchsorted(t, trip_time_s, side="right"))
    i0 = int(np.searchsorted(t, max(trip_time_s - window_s, start_s)))
    if i1 - i0 < 50:
        out["kind"] = "unknown"
        out["text"] = f"{cause}: too few samples before the trip to say why"
        return out
    f, growth, a0, a1 = _oscillation(t[i0:i1], np.asarray(data["force_command_n"])[i0:i1],
                                     min_hz, max_hz)
    out.update(frequency_hz=f, growth_per_s=growth, swing_start_n=a0, swing_end_n=a1)
    if "stability guard" in cause:
        out["kind"] = "stability guard"
        text = "stability guard: the actuation fed energy into the floater, tripped before any limit"
        if math.isfinite(f):
            text += (f"; the force command swings at {f:.2f} Hz" + (
                f", growing at {growth:.2f} 1/s ({a0:.2f} N to {a1:.2f} N)"
                if math.isfinite(growth) else ""))
        if "target_left_m" in data:
            x = np.asarray(data["target_left_m"])[i0:i1]
            limit = float(scenario.get("drive", {}).get("software_limit_left_m", 0.4))
            out.update(stroke_m=float(x[np.argmax(np.abs(x))]), limit_m=limit)
            text += (f"; mooring drive set point {out['stroke_m']:+.3f} m against its "
                     f"+-{limit:g} m limit")
        out["text"] = text
        return out
    lim = _limit_of(cause, scenario)
    if lim is not None and lim[0] in data:
        col, what, limit = lim
        x = np.asarray(data[col])[i0:i1]
        stroke = float(x[np.argmax(np.abs(x))])
        half = np.nonzero(np.abs(x) < 0.5 * limit)[0]
        out.update(quantity=what, stroke_m=stroke, limit_m=limit,
                   from_half_s=float(t[i1 - 1] - t[i0 + half[-1]]) if len(half) else None)
        # how far the oscillating part alone swings the tripping quantity at the end
        out["quantity_swing_m"] = _oscillation(t[i0:i1], x, min_hz, max_hz)[3]
    jump = None
    j0 = int(np.searchsorted(t, trip_time_s - jump_window_s))
    for col, name in (("target_left_m", "mooring"), ("target_right_m", "environmental")):
        if col in data and i1 - j0 > 2:
            steps = np.abs(np.diff(np.asarray(data[col])[j0:i1]))
            before = np.abs(np.diff(np.asarray(data[col])[i0:j0]))
            usual = float(np.percentile(before, 99)) if len(before) > 10 else 0.0
            k = int(np.argmax(steps))
            # a jump: larger than a drive follows in a cycle and than the set point's own
            # steps before it [choice: 5 times their 99th percentile]
            if (steps[k] > max(jump_m, jump_factor * usual)
                    and (jump is None or steps[k] > jump[1])):
                jump = (name, float(steps[k]), float(t[j0 + k + 1]))
    if jump is not None:
        out.update(jump_drive=jump[0], jump_m=jump[1], jump_time_s=jump[2])
    # the oscillation, not the mean, took the quantity to its limit: its swing alone is at
    # least swing_share of the limit [choice: one half]
    carried = ("quantity_swing_m" not in out
               or out["quantity_swing_m"] >= swing_share * out["limit_m"])
    if math.isfinite(growth) and growth > growth_per_s and a1 > 2.0 * a0 and carried:
        # a runaway ends in large set-point steps too: the oscillation came first
        out["kind"] = "growing oscillation"
        out["text"] = (f"growing oscillation: the force command swings at {f:.2f} Hz, its swing "
                       f"grows at {growth:.2f} 1/s (from {a0:.2f} N to {a1:.2f} N), until {cause}")
    elif jump is not None:
        out["kind"] = "set-point jump"
        out["text"] = (f"set-point jump: the {jump[0]} drive's set point moved "
                       f"{jump[1] * 1e3:.1f} mm in one cycle at {jump[2]:.3f} s (a drive "
                       f"follows ~2 mm per cycle) with no growing oscillation before; then {cause}")
    else:
        out["kind"] = "quasi-static stroke"
        grown = (f"; no oscillation carried it there (command swing {a0:.2f} -> {a1:.2f} N "
                 f"at {f:.2f} Hz" + (f", {out['quantity_swing_m'] * 1e3:.0f} mm of the stroke"
                                     if "quantity_swing_m" in out else "") + ")"
                 if math.isfinite(f) else "")
        out["text"] = f"quasi-static stroke to a limit: {cause}{grown}"
    if "stroke_m" in out:
        out["text"] += (f"; {out['quantity']} {out['stroke_m']:+.3f} m against its "
                        f"+-{out['limit_m']:g} m limit")
        if out.get("from_half_s") is not None:
            out["text"] += f", {out['from_half_s']:.2f} s from half-way"
    return out
