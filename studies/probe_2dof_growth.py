"""The 2-DOF twin's loop oscillation at a carriage mass: trip, the stability map's criterion
and the oscillation's growth rate per axis (the coupled design check's comparison).

    python -m studies.probe_2dof_growth MASS_KG [MASS_KG ...] [--duration S]
                                            [--set KEY=VALUE ...]

One run of rthmt_mj/scenarios/rthmt_2dof.toml per mass (reference off). Per axis: the command force
(force_command_{x,y}_n) band-passed to map.oscillation_band_hz (2-8 Hz, the stability map's
band), its RMS over the last wave period (the map's probe_stable criterion: stable when the
run completes and that RMS <= map.oscillation_limit_n) and over 1 s windows, and the growth
rate (1/s) of a straight line through log(RMS) of the windows from 4 s on, up to the first
window above 5 N (rthmt_mj.procedures.rthmt.loop_band_growth: the small oscillation the linear model
describes; from there a limit cycle near 15 N or the runaway to a trip takes over) or the end
(a tripped run: 1 s before its trip). A positive rate grows (the linear loop unstable at that mass), a
negative one decays; near zero the rate is that of the noise floor (about 0.6-1 N of the
link's chatter and the waves in the band) and only bounds the boundary. One JSON line per mass.
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from rthmt_mj.loop.hybrid import HybridRun
from rthmt_mj.procedures.rthmt import loop_band_growth
from rthmt_mj.scenario import load_scenario

SCENARIO = Path(__file__).resolve().parents[1] / "rthmt_mj" / "scenarios" / "rthmt_2dof.toml"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("masses", type=float, nargs="+")
    ap.add_argument("--duration", type=float, default=20.0)
    ap.add_argument("--set", action="append", default=[])
    a = ap.parse_args()
    for mass in a.masses:
        s = load_scenario(SCENARIO, [f"rig.carriage_mass_kg={mass}", f"duration_s={a.duration}",
                                     "reference.enabled=false", *a.set])
        wall = time.perf_counter()
        run = HybridRun(s)
        r = run.run()
        names = list(run.channels)
        rows = np.asarray(r.rows, float)
        t = rows[:, names.index("t_s")]
        # a tripped run: the windows end 1 s before the trip (the runaway's last, nonlinear second)
        end = (r.trip_time_s - 1.0) if r.trip_time_s is not None else float(t[-1])
        out = {"mass_kg": mass, "duration_s": a.duration, "set": a.set, "outcome": r.outcome,
               "trip_time_s": r.trip_time_s, "trip_cause": r.trip_cause}
        stable = r.outcome == "completed"
        for ax in ("x", "y"):
            osc = loop_band_growth(t, rows[:, names.index(f"force_command_{ax}_n")], end,
                                   s.map.oscillation_band_hz, s.rthmt.wave_period_s)
            out[ax] = osc
            stable = stable and osc["last_period_rms_n"] <= s.map.oscillation_limit_n
        out["map_stable"] = stable
        out["wall_s"] = time.perf_counter() - wall
        print(json.dumps(out), flush=True)


if __name__ == "__main__":
    main()
