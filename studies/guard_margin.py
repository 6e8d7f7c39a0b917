"""The stability guard (issue 17 item 3, docs/explanation/compensation.md), measured two ways:

* ``margin``: each light-carriage runaway (mass, link latency) run twice, without the guard
  (the set-point/position limit trips: its time) and with it (the guard's trip time); the
  margin is the difference, aim >= 0.5 s;
* ``false``: SEEDS seeds each of rthmt_regular and rthmt_irregular at 15 kg with the guard
  on: any trip is a false trip; the guard's peak indicator against its trip threshold.

    nice python -m studies.guard_margin margin
    nice python -m studies.guard_margin false --seeds 20 --duration 15 --workers 2
    nice python -m studies.guard_margin false --scenarios rthmt_irregular.toml

Runs the loop only (HybridRun, no reference, no report). Prints one JSON line per run.
"""
from __future__ import annotations

import argparse
import dataclasses
import json
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

SCENARIOS = Path(__file__).resolve().parents[1] / "rthmt_mj" / "scenarios"
# the runaways: instability.toml's 2 kg and lighter carriages and longer latencies
# [choice: below the critical masses of README's table, RTHMT tuning]
RUNAWAYS = [(2.0, 0.002), (1.0, 0.002), (0.5, 0.002), (4.0, 0.002), (6.0, 0.002),
            (2.0, 0.016), (5.0, 0.016), (8.0, 0.016), (2.0, 0.032)]


def run_one(scenario: str, overrides: list[str], seed: int | None = None,
            watch_peak: bool = False) -> dict:
    from rthmt_mj.loop.hybrid import HybridRun
    from rthmt_mj.scenario import load_scenario

    s = load_scenario(SCENARIOS / scenario, overrides, seed=seed)
    s = dataclasses.replace(s, reference=dataclasses.replace(s.reference, enabled=False))
    h = HybridRun(s)
    r = h.run()
    out = {"scenario": scenario, "overrides": overrides, "seed": s.seed, "outcome": r.outcome,
           "trip_cause": r.trip_cause, "trip_time_s": r.trip_time_s}
    if s.rthmt.stability_guard:
        out["guard_peak_j"] = float(h.plc.read("MAIN.fbGuard.fPeak_J"))
        out["guard_trip_j"] = s.rthmt.guard_trip_j
    return out


def _margin_case(case):
    mass, latency = case
    base = [f"rig.carriage_mass_kg={mass}", f"link.latency_s={latency}"]
    plain = run_one("instability.toml", base)
    guarded = run_one("instability.toml", base + ["rthmt.stability_guard=true"])
    margin = (plain["trip_time_s"] - guarded["trip_time_s"]
              if plain["trip_time_s"] is not None and guarded["trip_time_s"] is not None else None)
    return {"mass_kg": mass, "latency_s": latency, "limit_trip_s": plain["trip_time_s"],
            "limit_cause": plain["trip_cause"], "guard_trip_s": guarded["trip_time_s"],
            "guard_cause": guarded["trip_cause"], "margin_s": margin}


def _false_case(case):
    scenario, seed, duration = case
    return run_one(scenario, [f"duration_s={duration}", "rthmt.stability_guard=true"], seed)


# the registered study's false-trip campaign [choice: 5 seeds of 15 s per sea, what fits a
# study's two minutes; `python -m studies.guard_margin false` runs more and longer]
STUDY_SEEDS, STUDY_DURATION_S = 5, 15.0


def run(out_dir: Path) -> dict:
    """The registered study (rthmt study run guard_margin): every runaway of RUNAWAYS with and
    without the guard, and STUDY_SEEDS seeds of the regular and the irregular sea with it."""
    from studies._common import fmt, table

    margins = [_margin_case(c) for c in RUNAWAYS]
    false = [_false_case((sc, seed, STUDY_DURATION_S))
             for sc in ("rthmt_regular.toml", "rthmt_irregular.toml")
             for seed in range(STUDY_SEEDS)]
    m_rows = [[fmt(r["mass_kg"], 1), fmt(1e3 * r["latency_s"], 0), fmt(r["limit_trip_s"], 3),
               r["limit_cause"] or "-", fmt(r["guard_trip_s"], 3), r["guard_cause"] or "-",
               fmt(r["margin_s"], 2)] for r in margins]
    f_rows = []
    for sc in ("rthmt_regular.toml", "rthmt_irregular.toml"):
        mine = [r for r in false if r["scenario"] == sc]
        trips = sum(r["outcome"] != "completed" for r in mine)
        peaks = [r["guard_peak_j"] for r in mine]
        f_rows.append([sc.removesuffix(".toml"), f"{len(mine)} x {STUDY_DURATION_S:g} s",
                       str(trips), f"{min(peaks):.4f}-{max(peaks):.4f}",
                       f"{mine[0]['guard_trip_j']:g}"])
    return {"values": {"margins": margins, "false_trips": false},
            "render": {"margin": table(["mass (kg)", "latency (ms)", "limit trip (s)",
                                        "its cause", "guard trip (s)", "its cause",
                                        "margin (s)"], m_rows),
                       "false": table(["scenario (guard on)", "seeds x duration", "trips",
                                       "guard peak (J)", "guard trip threshold (J)"], f_rows)}}


def main(argv=None) -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("mode", choices=("margin", "false"))
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--duration", type=float, default=60.0)
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--scenarios", nargs="+",
                    default=["rthmt_regular.toml", "rthmt_irregular.toml"])
    a = ap.parse_args(argv)
    if a.mode == "margin":
        cases, fn = RUNAWAYS, _margin_case
    else:
        cases = [(sc, seed, a.duration) for sc in a.scenarios for seed in range(a.seeds)]
        fn = _false_case
    with ProcessPoolExecutor(a.workers) as pool:
        for row in pool.map(fn, cases):
            print(json.dumps(row), flush=True)


if __name__ == "__main__":
    main()
