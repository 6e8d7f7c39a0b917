"""The 2-DOF twin's loop oscillation at a carriage mass: trip, the stability map's criterion
and the oscillation's growth rate per axis (the coupled design check's comparison).

    python experiments/probe_2dof_growth.py MASS_KG [MASS_KG ...] [--duration S]
                                            [--set KEY=VALUE ...]

One run of scenarios/rthmt_2dof.toml per mass (reference off). Per axis: the command force
(force_command_{x,y}_n) band-passed to map.oscillation_band_hz (2-8 Hz, the stability map's
band), its RMS over the last wave period (the map's probe_stable criterion: stable when the
run completes and that RMS <= map.oscillation_limit_n) and over 1 s windows, and the growth
rate (1/s) of a straight line through log(RMS) of the windows from GROWTH_FROM_S on, up to the
first window above LINEAR_LIMIT_N (the small oscillation the linear model describes; from
there a limit cycle near 15 N or the runaway to a trip takes over) or the end (a tripped run:
1 s before its trip). A positive rate grows (the linear loop unstable at that mass), a
negative one decays; near zero the rate is that of the noise floor (about 0.6-1 N of the
link's chatter and the waves in the band) and only bounds the boundary. One JSON line per mass.
"""
from __future__ import annotations

import argparse
import dataclasses
import json
import time
from pathlib import Path

import numpy as np
from scipy.signal import butter, sosfiltfilt

from rthmt_mj.loop.hybrid import HybridRun
from rthmt_mj.scenario import load_scenario

SCENARIO = Path(__file__).resolve().parents[1] / "scenarios" / "rthmt_2dof.toml"
GROWTH_FROM_S = 4.0  # after the 2 s command ramp (0.6-2.6 s) and its transient [choice]
WINDOW_S = 1.0
# the largest band RMS counted as small [choice: a third of the ~15 N limit cycle the 50-60 kg
# carriages settle in, five times the ~1 N noise floor]
LINEAR_LIMIT_N = 5.0


def axis_oscillation(t, cmd, end_s, band_hz, period_s):
    dt = t[1] - t[0]
    keep = t <= end_s
    y = sosfiltfilt(butter(4, band_hz, btype="band", fs=1.0 / dt, output="sos"), cmd[keep])
    tk = t[keep]
    last = float(np.std(y[tk > end_s - period_s]))
    edges = np.arange(GROWTH_FROM_S, end_s - WINDOW_S + 1e-9, WINDOW_S)
    rms = [float(np.std(y[(tk >= a) & (tk < a + WINDOW_S)])) for a in edges]
    n = next((i + 1 for i, r in enumerate(rms) if r > LINEAR_LIMIT_N), len(rms))
    n = max(n, min(3, len(rms)))
    rate = (float(np.polyfit(edges[:n] + 0.5 * WINDOW_S, np.log(rms[:n]), 1)[0]) if n >= 3
            else None)
    return {"last_period_rms_n": last, "window_rms_n": rms, "growth_per_s": rate,
            "growth_windows": n}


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
            osc = axis_oscillation(t, rows[:, names.index(f"force_command_{ax}_n")], end,
                                   s.map.oscillation_band_hz, s.rthmt.wave_period_s)
            out[ax] = osc
            stable = stable and osc["last_period_rms_n"] <= s.map.oscillation_limit_n
        out["map_stable"] = stable
        out["wall_s"] = time.perf_counter() - wall
        print(json.dumps(out), flush=True)


if __name__ == "__main__":
    main()
