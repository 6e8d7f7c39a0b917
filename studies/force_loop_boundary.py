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


def _wrong_models(floater: str) -> dict:
    """The critical Ki of models that leave one thing out (tests/test_force_loop_model.py
    checks that they miss): the link without its damping, the cell read without its filter
    and its cycle of delay."""
    from dataclasses import replace

    from rthmt_mj.design import force_loop
    from rthmt_mj.scenario import load_scenario

    s = load_scenario(ROOT / "rthmt_mj" / "scenarios" / "disturbance_rejection.toml", sets(floater, 1.0))
    p = force_loop.plant_of(s)
    return {"undamped link": force_loop.critical_ki(replace(p, link_damping_n_s_per_m=0.0)),
            "cell unfiltered": force_loop.critical_ki(replace(p, loadcell_filter=False))}


def plant_row(floater: str) -> dict:
    """The load link's mode and the rule's gains from the scenario's keys (the rule:
    studies/force_loop_tuning.py)."""
    import math

    from rthmt_mj.design import force_loop
    from rthmt_mj.scenario import load_scenario
    from studies.force_loop_tuning import DRY_CALIBRATED_KI_PER_S, RULE_MARGIN_DB

    s = load_scenario(ROOT / "rthmt_mj" / "scenarios" / "disturbance_rejection.toml",
                      ['rig.actuation="force"'] + (hull_overrides() if floater == "hull" else []))
    held, free = force_loop.plant_of(s), force_loop.plant_of(s, held=False)
    k, m, c = held.link_stiffness_n_per_m, held.forcer_mass_kg, held.link_damping_n_s_per_m
    zeta = c / (2 * math.sqrt(k * m))
    rule = force_loop.tuned_gains(held, RULE_MARGIN_DB, 0.0, DRY_CALIBRATED_KI_PER_S)
    return {"link_hz": math.sqrt(k / m) / (2 * math.pi), "link_zeta": zeta,
            "ki_estimate_per_s": 2 * zeta * math.sqrt(k / m),
            "critical_held_per_s": force_loop.critical_ki(held),
            "critical_free_per_s": force_loop.critical_ki(free),
            "rule_ki_per_s": rule, "package_ki_per_s": s.actuation.force_ki_per_s,
            "free_margin_db": force_loop.gain_margin_db(free, 0.0, rule)}


def run(out_dir: Path) -> dict:
    """The registered study (rthmt study run force_loop): every Ki of KI on the twin's
    disturbance rejection test per floater, the model's critical Ki and ringing beside it,
    the wrong models' critical Ki, the load link's mode and the design rule's gains."""
    from studies._common import fmt, table

    rows = [one((f, ki)) for f in KI for ki in KI[f]]
    values, t_rows, m_rows = {}, [], []
    for f in KI:
        mine = [r for r in rows if r["floater"] == f]
        # the bracket: the first Ki that rings and the last quiet one below it; a quiet Ki
        # above the first ringing one (friction near the boundary) is named beside it
        above = min((r["ki_per_s"] for r in mine if r["rings"]), default=None)
        below = max((r["ki_per_s"] for r in mine if not r["rings"]
                     and (above is None or r["ki_per_s"] < above)), default=None)
        quiet_above = [r["ki_per_s"] for r in mine if not r["rings"] and above is not None
                       and r["ki_per_s"] > above]
        plant, wrong = plant_row(f), _wrong_models(f)
        ringing = [r for r in mine if r["rings"]]
        quiet = [r for r in mine if not r["rings"]]
        values[f] = {"runs": mine, "twin_stable_ki_per_s": below, "twin_ringing_ki_per_s": above,
                     "quiet_above_ki_per_s": quiet_above,
                     "plant": plant, "wrong_models": wrong}
        t_rows.append([
            f"{f}, held",
            ", ".join(f"{r['ki_per_s']:g} ({r['error_rms_n']:.1f} N, {r['top_line_hz']:.1f} Hz)"
                      for r in ringing) or "-",
            ", ".join(f"{r['ki_per_s']:g}" for r in quiet) + (
                f" ({min(r['error_rms_n'] for r in quiet):.1f}-"
                f"{max(r['error_rms_n'] for r in quiet):.1f} N)" if quiet else ""),
            f"{fmt(below, 0)}-{fmt(above, 0)}" + (
                " (quiet again at " + ", ".join(f"{k:g}" for k in quiet_above) + ")"
                if quiet_above else ""), fmt(plant["critical_held_per_s"], 2),
            "-" if not ringing else
            f"{min(r['model_ringing_hz'] for r in ringing):.1f}-"
            f"{max(r['model_ringing_hz'] for r in ringing):.1f}"])
        m_rows.append([f, fmt(plant["link_hz"], 1), fmt(100 * plant["link_zeta"], 1),
                       fmt(plant["ki_estimate_per_s"], 1), fmt(plant["critical_held_per_s"], 2),
                       fmt(plant["critical_free_per_s"], 2), fmt(wrong["undamped link"], 1),
                       fmt(wrong["cell unfiltered"], 1), fmt(plant["rule_ki_per_s"], 1),
                       fmt(plant["free_margin_db"], 1), fmt(plant["package_ki_per_s"], 1)])
    from studies.force_loop_tuning import RULE_MARGIN_DB

    return {"values": values, "render": {
        "twin": table(["floater", "Ki [1/s] the twin rang at (error RMS, largest line)",
                       "quiet at Ki [1/s] (error RMS)", "twin's bracket [1/s]",
                       "model's critical Ki [1/s]", "model's ringing [Hz]"], t_rows),
        "model": table(["floater", "link resonance, floater fixed [Hz]",
                        "link damping [% of critical]", "2 zeta w_n [1/s]",
                        "critical Ki, held [1/s]", "critical Ki, free on its springs [1/s]",
                        "critical Ki, link undamped [1/s]", "critical Ki, cell unfiltered [1/s]",
                        f"the rule's Ki ({RULE_MARGIN_DB:g} dB margin, held) [1/s]", "free floater's margin at it [dB]",
                        "the package's Ki [1/s]"], m_rows)}}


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
