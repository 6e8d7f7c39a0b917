"""The force concept's stability boundary in Ki on the twin, against the linear model of the
loop (rthmt_mj/design/force_loop.py), recorded into tests/reference/force_loop_twin.json
(tests/test_force_loop_model.py compares the model against it):

    python -m studies.force_loop_boundary [--floaters dry hull] [--out FILE]

Per floater (the dry rig; the hull in water, held by the qualification tests' grip as in
studies/actuation_comparison.py) and per Ki (Kp 0): the disturbance rejection test
(scenarios/disturbance_rejection.toml, rig.actuation="force") on the twin; the force error's
band 30-70 Hz (the load link's resonance) per second of the run, its largest spectral line,
and whether the loop rings: the band in the last second of the motion more than GROWTH times
the band in its second second (the first at full amplitude), or above RINGING_N. The model's
least-damped eigenvalue and critical Ki beside each.
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

from studies import ROOT, hull_overrides

OUT = ROOT / "tests" / "reference" / "force_loop_twin.json"
KI = {"dry": [20.0, 40.0, 45.0, 50.0, 55.0, 60.0, 80.0],
      "hull": [5.0, 10.0, 12.0, 13.0, 14.0, 15.0, 16.0, 20.0]}
# the band grew by half over the motion's full-amplitude periods [choice: the runs that do not
# ring keep it within 0.9-1.1 of its first full-amplitude second, every run that rings (a
# growth the forcer's friction limits to a limit cycle near the boundary) grows 1.9-fold or
# more; a first pass at 3 called hull Ki 15 and dry Ki 55, growing 1.9- and 2.0-fold, quiet]
GROWTH = 1.5
RINGING_N = 50.0  # or stands above 50 N RMS in the band (the no-ringing runs: 0.5-6 N)


def sets(floater: str, ki: float) -> list[str]:
    HULL = hull_overrides()

    return (['rig.actuation="force"', "actuation.force_kp=0.0",
             f"actuation.force_ki_per_s={ki!r}"] + (HULL if floater == "hull" else []))


def band_per_second(t, err, dt: float) -> list[float]:
    """The error's RMS in 30-70 Hz over each whole second of ``t`` (from 0)."""
    import numpy as np

    out = []
    for a in np.arange(0.0, float(t[-1]) - 1.0 + 1e-9, 1.0):
        e = err[(t >= a) & (t < a + 1.0)]
        sp = np.fft.rfft(e - e.mean())
        f = np.fft.rfftfreq(len(e), dt)
        band = (f > 30.0) & (f < 70.0)
        out.append(float(np.sqrt(2.0 * np.sum(np.abs(sp[band]) ** 2)) / len(e)))
    return out


def one(job) -> dict:
    floater, ki = job
    from rthmt_mj.design import force_loop
    from rthmt_mj.procedures.qualification import _after_start, run_disturbance_rejection
    from rthmt_mj.scenario import load_scenario

    s = load_scenario(ROOT / "rthmt_mj" / "scenarios" / "disturbance_rejection.toml", sets(floater, ki))
    m, data = run_disturbance_rejection(s)
    d = _after_start(data)
    band = band_per_second(d["t_s"], d["true_n"] - d["command_n"], s.cycle_s)
    q = s.qualification
    last = int(q.motion_period_s * (q.motion_periods + 1)) - 1  # the motion's last second
    first = int(q.motion_period_s)  # the first second at full amplitude
    rings = band[last] > GROWTH * band[first] or band[last] > RINGING_N
    p = force_loop.plant_of(s)
    z, f_model = force_loop.least_damped(p, 0.0, ki)
    top = m["true_error_spectrum_peaks"][0]
    return {"floater": floater, "ki_per_s": ki, "rings": bool(rings), "band_rms_n": band,
            "error_rms_n": m["true_error_rms_n"], "error_peak_n": m["true_error_peak_n"],
            "top_line_hz": top["frequency_hz"], "top_line_n": top["amplitude_n"],
            "model_least_damped_abs_z": z, "model_ringing_hz": f_model}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--floaters", nargs="+", default=["dry", "hull"], choices=["dry", "hull"])
    ap.add_argument("--out", default=str(OUT))
    ap.add_argument("--jobs", type=int, default=2)
    a = ap.parse_args()
    from concurrent.futures import ProcessPoolExecutor

    from rthmt_mj.design import force_loop
    from rthmt_mj.scenario import load_scenario

    jobs = [(f, ki) for f in a.floaters for ki in KI[f]]
    with ProcessPoolExecutor(a.jobs) as pool:
        rows = list(pool.map(one, jobs))
    result = {"growth": GROWTH, "ringing_n": RINGING_N, "runs": rows, "boundary": {}}
    for f in a.floaters:
        mine = sorted((r for r in rows if r["floater"] == f), key=lambda r: r["ki_per_s"])
        below = max((r["ki_per_s"] for r in mine if not r["rings"]), default=None)
        above = min((r["ki_per_s"] for r in mine if r["rings"]), default=None)
        s = load_scenario(ROOT / "rthmt_mj" / "scenarios" / "disturbance_rejection.toml", sets(f, 1.0))
        result["boundary"][f] = {"twin_stable_ki_per_s": below, "twin_ringing_ki_per_s": above,
                                 "model_critical_ki_per_s": force_loop.critical_ki(
                                     force_loop.plant_of(s))}
        for r in mine:
            print(f"{f:5s} Ki {r['ki_per_s']:5.1f}: rings {r['rings']!s:5s} error RMS "
                  f"{r['error_rms_n']:9.3f} N, top line {r['top_line_hz']:5.1f} Hz "
                  f"{r['top_line_n']:8.2f} N; model |z| {r['model_least_damped_abs_z']:.5f} "
                  f"at {r['model_ringing_hz']:.1f} Hz")
        print(f"{f}: twin stable at {below}, rings at {above}; model critical Ki "
              f"{result['boundary'][f]['model_critical_ki_per_s']:.2f}")
    Path(a.out).write_text(json.dumps(result, indent=1) + "\n")


if __name__ == "__main__":
    main()
