"""Re-evaluate a finished 1-DOF RTHMT run with today's criteria (issue 14 item 7).

    python -m studies.criteria_before_after RUN_DIR [--deck-dir DIR] [--json OUT]

Reads the run's timeseries and summary.json, rebuilds its scenario and computes J1-J5 as
rthmt_mj.procedures.rthmt.rthmt_metrics does now (desired = a fresh FEM along the recorded motion,
achieved = the force rings as SurgeForce combines them). ``--deck-dir``: where the run's
decks were (a run made on older decks is judged against the FEM it ran). Prints the old
summary's J values beside the new ones: the same recording, two yardsticks.
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from rthmt_mj.config import build
from rthmt_mj.loop.hybrid import HybridResult
from rthmt_mj.procedures.rthmt import rthmt_metrics
from rthmt_mj.record.timeseries import read_timeseries
from rthmt_mj.scenario import Scenario


def reevaluate(run_dir: Path, deck_dir: Path | None = None) -> dict:
    summary = json.loads((run_dir / "summary.json").read_text())
    # summary.json writes infinities as null: leave those keys at their defaults
    table = {k: ({kk: vv for kk, vv in v.items() if vv is not None} if isinstance(v, dict) else v)
             for k, v in summary["scenario"].items() if v is not None and k != "map"}
    if deck_dir is not None:
        table["fem"] = dict(table["fem"], deck=str(deck_dir / Path(table["fem"]["deck"]).name))
    s = build(Scenario, table)
    old = summary["metrics"]
    times = {name: float(t.split(" s ")[0]) for t in old["start_up"]
             for name in [t.split(" s ", 1)[1]]}
    result = HybridResult(outcome=old["outcome"], trip_cause=old.get("trip_cause"),
                          trip_time_s=old.get("trip_time_s"), start_time_s=times["startRTHMT"],
                          run_time_s=times["runRTHMT"], fem_steps=old.get("fem_steps", 0),
                          drives_off_time_s=old.get("drives_off_time_s"),
                          end_stop_time_s=old.get("end_stop_time_s"))
    ts = read_timeseries(run_dir)
    data = {k: ts.column(k).to_numpy() for k in ts.column_names}
    new, _ = rthmt_metrics(s, result, data)
    keys_old = ("J1_ms", "J2", "J3", "J4", "J5")
    keys_new = ("J1_ms", "J2_pct", "J3_pct", "J4_pct", "J5_pct", "lag_parts_ms",
                "command_spring_lag_ms", "command_spring_rms_error_ratio")
    return {"run": str(run_dir), "outcome": old["outcome"], "trip_time_s": old.get("trip_time_s"),
            "before": {k: old.get(k) for k in keys_old},
            "after": {k: new.get(k) for k in keys_new}}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("run_dir", type=Path, nargs="+")
    ap.add_argument("--deck-dir", type=Path, default=None)
    ap.add_argument("--json", type=Path, default=None)
    a = ap.parse_args()
    out = [reevaluate(r, a.deck_dir) for r in a.run_dir]
    for o in out:
        print(json.dumps(o, default=lambda v: float(v) if isinstance(v, np.floating) else str(v)))
    if a.json:
        a.json.write_text(json.dumps(out, indent=1, default=float))


if __name__ == "__main__":
    main()
