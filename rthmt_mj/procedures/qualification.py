"""The actuators' two qualification tests ("Performance of a Cable-Driven Robot Used for
Cyber-Physical Testing of Floating Wind Turbines", J. Mar. Sci. Eng. 12, 1669, 2024), run on
the rig twin with its PLC in the loop, for any actuation concept (actuation.concept).

The force command enters where the FEM's does: MAIN.DoubleFromJava (full scale; the PLC scales
it), with MAIN.HlATime advanced each cycle as a link would. No FEM runs. Appendix E's start-up
runs as in an RTHMT run (drives on, calibration, startRTHMT, runRTHMT).

* load_tracking: the floater held by a stiff grip; stepped sines of force, one frequency after
  the other, each a whole number of periods starting at zero phase; per frequency the first
  harmonic of the measured force over the commanded one (gain, phase). Two measured forces:
  the mooring force the actuation truly puts on the floater (the twin's physics) and the one
  its load cells / force rings read (what a lab sees).
* disturbance_rejection: the floater driven through a large sine of surge by a stiff grip on a
  prescribed path while the actuation is asked a constant force; the force error's RMS, peak
  and spectrum.

The mooring force on the floater is, for every concept, everything that pulls it except the
environmental drive's own motion: right spring - k (env drive - its rest) - the mooring
actuation's pull (rthmt_mj/rig/concepts.py), as the RTHMT loop records it.
"""
from __future__ import annotations

import math

import numpy as np

from ..loop.held_rig import QualificationRun
from ..rig.package import package_of


def segments(q) -> list[tuple[float, float, float]]:
    """(frequency, start offset, duration) of each stepped sine: ceil(settle_s f) settle
    periods then periods_per_frequency fitted ones, a whole number in all."""
    out, t = [], 0.0
    for f in q.frequencies_hz:
        n_settle = max(1, math.ceil(q.settle_s * f))
        n_fit = max(1, math.ceil(q.periods_per_frequency))
        out.append((f, t, (n_settle + n_fit) / f))
        t += (n_settle + n_fit) / f
    return out


def first_harmonic(t, y, f_hz) -> complex:
    """Least-squares a cos + b sin (+ mean) at f over the samples: a complex amplitude."""
    w = 2 * math.pi * f_hz
    A = np.column_stack([np.cos(w * t), np.sin(w * t), np.ones_like(t)])
    a, b, _ = np.linalg.lstsq(A, y, rcond=None)[0]
    return complex(b, a)  # y = Im(c e^{iwt}): sin has amplitude b, cos a


def bandwidth_hz(freqs, values, limit) -> float | None:
    """The first frequency where ``values`` (|gain dB| or |phase deg|) passes ``limit``,
    interpolated in log frequency between the two measured frequencies around it; None if it
    never does in the range, 0.0 if it does already at the lowest (below the range: nothing
    measured to interpolate from)."""
    for i, v in enumerate(values):
        if v > limit:
            if i == 0:
                return 0.0
            f0, f1, v0, v1 = freqs[i - 1], freqs[i], values[i - 1], v
            u = (limit - v0) / (v1 - v0)
            return float(math.exp(math.log(f0) + u * (math.log(f1) - math.log(f0))))
    return None


def bode(data: dict, q) -> dict:
    t = data["t_s"]
    rows = []
    for f, start, dur in segments(q):
        n_fit = max(1, math.ceil(q.periods_per_frequency))
        w = (t >= start + dur - n_fit / f - 1e-9) & (t < start + dur - 1e-9)
        c = first_harmonic(t[w], data["command_n"][w], f)
        row = {"frequency_hz": f}
        for name in forces(data):
            h = first_harmonic(t[w], data[f"{name}_n"][w], f) / c
            phase = math.degrees(math.atan2(h.imag, h.real))
            row[f"{name}_gain"] = abs(h)
            row[f"{name}_phase_deg"] = phase
            row[f"{name}_lag_ms"] = -phase / 360.0 / f * 1e3
        rows.append(row)
    out = {"bode": rows}
    freqs = [r["frequency_hz"] for r in rows]
    for name in forces(data):
        db = [abs(20 * math.log10(max(r[f"{name}_gain"], 1e-12))) for r in rows]
        ph = [abs(r[f"{name}_phase_deg"]) for r in rows]
        out[f"{name}_bandwidth_3db_hz"] = bandwidth_hz(freqs, db, 3.0)
        out[f"{name}_bandwidth_10deg_hz"] = bandwidth_hz(freqs, ph, 10.0)
    return out


def run_load_tracking(s) -> tuple[dict, dict]:
    q = s.qualification
    segs = segments(q)
    total = segs[-1][1] + segs[-1][2]
    amp = q.force_amplitude_n

    def command(t):
        for f, start, dur in segs:
            if t < start + dur:
                return amp * math.sin(2 * math.pi * f * (t - start))
        return 0.0

    runner = QualificationRun(s)
    data = runner.run(s.rthmt.run_s + total + 0.01, command)
    m = _outcome(data)
    after = _after_start(data)
    m.update(bode(after, q))
    if runner_concept(s) == "springs":
        from .dry_metrics import lag_ms

        m["drive_position_lag_ms"] = lag_ms(after["drive_left_set_m"], after["drive_left_m"],
                                            s.cycle_s)
    return m, data


def run_disturbance_rejection(s) -> tuple[dict, dict]:
    q = s.qualification
    w = 2 * math.pi / q.motion_period_s
    a = q.motion_amplitude_m
    ramp = q.motion_period_s  # the amplitude grows over the first period (no velocity jump)

    def path(t):
        g = min(t / ramp, 1.0)
        dg = 1.0 / ramp if t < ramp else 0.0
        s_, c_ = math.sin(w * t), math.cos(w * t)
        return g * a * s_, a * (g * w * c_ + dg * s_)

    total = q.motion_period_s * (q.motion_periods + 1)
    runner = QualificationRun(s)
    data = runner.run(s.rthmt.run_s + total + 0.01, lambda t: q.constant_force_n, path)
    m = _outcome(data)
    d = _after_start(data)
    win = d["t_s"] >= ramp  # the full-amplitude periods
    dt = s.cycle_s
    for name in forces(data):
        err = d[f"{name}_n"][win] - d["command_n"][win]
        m[f"{name}_error_rms_n"] = float(np.sqrt(np.mean((err - 0.0) ** 2)))
        m[f"{name}_error_peak_n"] = float(np.max(np.abs(err)))
        m[f"{name}_error_mean_n"] = float(np.mean(err))
        spec = np.abs(np.fft.rfft(err)) * 2 / len(err)
        freqs = np.fft.rfftfreq(len(err), dt)
        top = np.argsort(spec[1:])[::-1][:3] + 1
        m[f"{name}_error_spectrum_peaks"] = [{"frequency_hz": float(freqs[i]),
                                              "amplitude_n": float(spec[i])} for i in top]
        data[f"{name}_error_spectrum"] = (freqs, spec)
    m["surge_amplitude_m"] = float(np.max(np.abs(d["surge_m"][win])))
    if np.isfinite(d["line_left_n"]).all():  # a cable rig: its lines' least tension
        m["line_min_tension_n"] = float(min(d["line_left_n"].min(), d["line_right_n"].min()))
    return m, data


def forces(data: dict) -> tuple:
    """The measured forces a run has: the true one, and the force rings' where the rig has
    rings on the axis (a rig without load cells has no measured force: NaN)."""
    return ("true", "measured") if np.isfinite(data["measured_n"]).any() else ("true",)


def _after_start(data: dict) -> dict:
    keep = data["t_s"] >= 0
    return {k: v[keep] for k, v in data.items() if isinstance(v, np.ndarray)}


def _outcome(data: dict) -> dict:
    trip = data.get("trip")
    if trip is None:
        return {"outcome": "completed", "trip_cause": None}
    return {"outcome": "tripped", "trip_time_s": trip[0], "trip_cause": f"trip cause {trip[1]}"
            + (f" ({trip[2]})" if trip[2] else "")}


def run_qualification(s, run_dir) -> dict:
    """A qualification kind into a run folder: qualification.parquet (the series after
    runRTHMT), the metrics for summary.json; report.png draws them
    (rthmt_mj/record/report_qualification.py)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    runner = run_load_tracking if s.kind == "load_tracking" else run_disturbance_rejection
    m, data = runner(s)
    series = _after_start(data)
    # every drive's position, one column each by its name
    drives = series.pop("drives_m", None)
    if drives is not None:
        for i, d in enumerate(package_of(s.rig).drives):
            series[f"drive_{d.name}_m"] = drives[:, i]
    pq.write_table(pa.table(series), run_dir.path / "qualification.parquet")
    for name in ("true", "measured"):
        spec = data.get(f"{name}_error_spectrum")
        if spec is not None:
            pq.write_table(pa.table({"frequency_hz": spec[0], "amplitude_n": spec[1]}),
                           run_dir.path / f"{name}_error_spectrum.parquet")
    m["concept"] = runner_concept(s)
    m["simulated_time_s"] = float(len(data["t_s"]) * s.cycle_s)
    return m


def runner_concept(s) -> str:
    return package_of(s.rig).actuation
