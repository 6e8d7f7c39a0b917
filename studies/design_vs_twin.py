"""The design check's predictions against a twin run of the same scenario, per coupled DOF:
the floater's stroke, each drive's stroke, the mooring force's peak, each drive's peak
force, RMS force and I2t state at the run's end.

    python -m studies.twin_drives rthmt_mj/scenarios/rthmt_regular.toml /tmp/twin_regular
    python -m studies.design_vs_twin rthmt_mj/scenarios/rthmt_regular.toml /tmp/twin_regular [KEY=VALUE ...]

(KEY=VALUE: the --set overrides the twin ran with; twin_drives.py runs the twin through
rthmt_mj.run.run_file and adds the drives' motor force and I2t state, drives.npz.)

The twin's numbers come from its time series: the floater's true surge from rest (1 DOF) or
the carriage's position (2 DOF), the drive wagons' positions from home, the FEM's force
scaled to the rig (its change from the first exchange), and drives.npz. The design's drive
forces are |m_d a - T| + the wagon's friction; the twin's are MuJoCo's actuator force,
which carries the same friction inside the wagon's joint. Only the samples before a trip
count (a twin that trips is reported as such).
"""
import json
import sys
from pathlib import Path

import numpy as np

from rthmt_mj.design.check import design_check
from rthmt_mj.record.timeseries import read_timeseries
from rthmt_mj.rig.package import package_of
from rthmt_mj.scaling import for_scenario
from rthmt_mj.scenario import load_scenario

AXES = {0: ("x", " (surge)"), 1: ("y", " (sway)")}


def _peak_force(f: np.ndarray) -> float:
    started = f != 0
    return float(np.max(np.abs(f[started] - f[started][0]))) if started.any() else 0.0


STARTED_S = 1.0  # after the start-up sequence (runRTHMT at 0.6 s)
LOOP_BAND_HZ = 20.0  # the stability model's band (0.5-20 Hz): what the linear model contains


def loop_band(f: np.ndarray, dt_s: float) -> np.ndarray:
    """``f`` below LOOP_BAND_HZ (FFT mask): the force without the link-rate chatter."""
    F = np.fft.rfft(f)
    F[np.fft.rfftfreq(len(f), dt_s) > LOOP_BAND_HZ] = 0.0
    return np.fft.irfft(F, len(f))


def thermal_state(s, f: np.ndarray) -> float:
    """rthmt_mj.rig.drive's I2t state after the force series ``f`` (one value a cycle)."""
    from scipy.signal import lfilter

    a = s.cycle_s / s.drive.thermal_time_constant_s
    return float(lfilter([a], [1.0, a - 1.0], (f / s.drive.continuous_force_n) ** 2)[-1])


def twin_values(s, folder: Path) -> dict:
    """Per axis tag: the twin's peaks (model scale)."""
    t = read_timeseries(folder).to_pydict()
    col = {k: np.asarray(v, float) for k, v in t.items()}
    summary = json.loads((folder / "summary.json").read_text())
    stop = summary.get("trip_time_s")
    keep = col["t_s"] < stop if stop else np.ones(len(col["t_s"]), bool)
    pkg = package_of(s.rig)
    two = s.kind == "rthmt_2dof"
    drives = np.load(folder / "drives.npz")
    dkeep = drives["t_s"] < stop if stop else np.ones(len(drives["t_s"]), bool)
    names = list(drives["names"])
    sc = for_scenario(s)
    out = {}
    for axis_index, (axis, tag) in AXES.items():
        if axis_index and not two:
            break
        tag = tag if two else ""
        floater = col[f"carriage_{axis}_m"] if two else col["surge_true_m"]
        fem = col[f"fem_force_{axis}_full_n"] if two else col["fem_force_full_n"]
        v = {"floater stroke": float(np.max(np.abs(floater[keep]))),
             "mooring force peak": float(sc.force_to_model(_peak_force(fem[keep])))}
        for d in pkg.drives:
            if d.axis != axis_index:
                continue
            role = "mooring drive" if d.role == "mooring" else "environmental drive"
            v[f"{role} stroke"] = float(np.max(np.abs(col[f"drive_{d.name}_m"][keep])))
            j = names.index(d.name)
            f = drives["force_n"][dkeep, j]
            v[f"{role} peak force"] = float(np.max(np.abs(f)))
            # the start-up's drives-on and calibration (0.05-0.6 s) are not in the design's model
            v[f"{role} peak force after start-up"] = float(np.max(np.abs(
                f[drives["t_s"][dkeep] >= STARTED_S])))
            v[f"{role} RMS force"] = float(np.sqrt(np.mean(f ** 2)))
            v[f"{role} I2t"] = float(drives["theta"][dkeep, j][-1])
            low = loop_band(f, s.cycle_s)
            v[f"{role} peak force, loop band"] = float(np.max(np.abs(low)))
            v[f"{role} RMS force, loop band"] = float(np.sqrt(np.mean(low ** 2)))
            v[f"{role} I2t, loop band"] = thermal_state(s, low)
        out[tag] = v
    out["_trip"] = (summary.get("trip_cause"), stop)
    return out


def design_values(s) -> dict:
    lines = {ln["quantity"]: ln for ln in design_check(s)["lines"]}
    out = {}
    for tag in ("", " (surge)", " (sway)"):
        if f"floater stroke{tag}" not in lines:
            continue
        v = {}
        for q in ("floater stroke", "mooring drive stroke", "environmental drive stroke"):
            v[q] = lines[f"{q}{tag}"]["value"]
        note = lines[f"friction / mooring force{tag}"]["note"]
        v["mooring force peak"] = float(note.split("peak ")[1].split(" N")[0])
        for role in ("mooring drive", "environmental drive"):
            v[f"{role} peak force"] = lines[f"{role} peak force{tag}"]["value"]
            v[f"{role} I2t"] = lines[f"{role} I2t{tag}"]["value"]
            v[f"{role} RMS force"] = float(lines[f"{role} I2t{tag}"]["note"].split("RMS ")[1]
                                           .split(" N")[0])
        for q in ("floater mass / critical mass", "delay margin"):
            v[q] = (lines[f"{q}{tag}"]["value"], lines[f"{q}{tag}"]["note"])
        out[tag] = v
    return out


QUANTITIES = ("floater stroke", "mooring drive stroke", "environmental drive stroke",
              "mooring force peak", "mooring drive peak force", "mooring drive RMS force",
              "mooring drive I2t", "environmental drive peak force",
              "environmental drive RMS force", "environmental drive I2t")
UNITS = {"stroke": "m", "force": "N", "peak": "N", "I2t": ""}


def rows_of(design: dict, twin: dict) -> list[tuple]:
    """(quantity, design, twin, error, the twin below the loop band, the twin's peak after the
    start-up) per quantity and axis."""
    rows = []
    for tag, dv in design.items():
        tv = twin[tag]
        for q in QUANTITIES:
            unit = next(u for k, u in UNITS.items() if q.endswith(k))
            d, w = dv[q], tv[q]
            err = f"{100 * (d - w) / w:+.0f} %" if w else "-"
            low = tv.get(f"{q}, loop band")
            started = tv.get(f"{q} after start-up")
            rows.append((f"{q}{tag}", f"{d:.3g} {unit}".strip(), f"{w:.3g} {unit}".strip(), err,
                         "" if low is None else f"{low:.3g} {unit}".strip(),
                         "" if started is None else f"{started:.3g} {unit}".strip()))
    return rows


# the registered study's scenarios [choice: the two dry seas, whose twin runs take seconds;
# the hull's and the 2-DOF rig's twin runs take minutes]
STUDY_SCENARIOS = ("rthmt_regular", "rthmt_irregular")


def run(out_dir: Path) -> dict:
    """The registered study (rthmt study run design_vs_twin): STUDY_SCENARIOS, each its twin
    (studies/twin_drives.py) and its design check, the table of docs/explanation/design-check.md."""
    import tempfile

    from rthmt_mj.shipped import SCENARIOS_DIR
    from studies import twin_drives
    from studies._common import table

    values, out = {}, []
    for name in STUDY_SCENARIOS:
        path = SCENARIOS_DIR / f"{name}.toml"
        s = load_scenario(path)
        with tempfile.TemporaryDirectory() as tmp:
            twin_drives.main([str(path), tmp])
            twin = twin_values(s, Path(tmp))
        design = design_values(s)
        values[name] = {"twin": twin, "design": {t: {k: v for k, v in d.items()
                                                     if not isinstance(v, tuple)}
                                                 for t, d in design.items()}}
        cause, at = twin["_trip"]
        label = name if not cause else f"{name} (twin tripped at {at:.1f} s: {cause})"
        for i, r in enumerate(rows_of(design, twin)):
            out.append([label if i == 0 else "", *r])
    return {"values": values, "render": {"table": table(
        ["scenario", "quantity", "design check", "twin", "error",
         f"twin below {LOOP_BAND_HZ:g} Hz", f"twin after the start-up (t >= {STARTED_S:g} s)"],
        out)}}


def main(argv):
    s = load_scenario(argv[0], argv[2:])
    twin = twin_values(s, Path(argv[1]))
    design = design_values(s)
    rows = rows_of(design, twin)
    print(f"| {s.name} | design check | twin | error | twin below {LOOP_BAND_HZ:g} Hz | "
          f"twin after the start-up |\n|---|---|---|---|---|---|")
    for r in rows:
        print("| " + " | ".join(r) + " |")
    cause, at = twin["_trip"]
    if cause:
        print(f"twin tripped at {at} s: {cause} (its values are before the trip)")
    for tag, dv in design.items():
        for q in ("floater mass / critical mass", "delay margin"):
            print(f"{q}{tag}: {dv[q][0]:.3g} ({dv[q][1]})")
    print(json.dumps({"scenario": s.name, "twin": twin, "design": {
        t: {k: v for k, v in d.items() if not isinstance(v, tuple)} for t, d in design.items()}}))


if __name__ == "__main__":
    main(sys.argv[1:])
