"""Issue 14 item 9: the 2-DOF rig's critical carriage mass at a mesh, by bisection.

    python -m studies.bisect_2dof ELEMENTS_PER_LINE [--lo KG] [--hi KG] [--tol KG]
                                      [--duration S] [--set KEY=VALUE ...]

Short runs of rthmt_mj/scenarios/rthmt_2dof.toml (stable: completes without a trip) at
fem.elements_per_line = ELEMENTS_PER_LINE, bisection on rig.carriage_mass_kg as
rthmt_mj.procedures.rthmt.bisect_critical_mass does it for the 1-DOF map.
"""
from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from rthmt_mj.loop.hybrid import HybridRun
from rthmt_mj.procedures.rthmt import bisect_critical_mass
from rthmt_mj.scenario import load_scenario

SCENARIO = Path(__file__).resolve().parents[1] / "rthmt_mj" / "scenarios" / "rthmt_2dof.toml"


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("elements_per_line", type=int)
    ap.add_argument("--lo", type=float, default=10.0)
    ap.add_argument("--hi", type=float, default=40.0)
    ap.add_argument("--tol", type=float, default=0.25)
    ap.add_argument("--duration", type=float, default=12.0)
    ap.add_argument("--set", action="append", default=[])
    a = ap.parse_args()

    def probe(mass):
        s = load_scenario(SCENARIO, [f"fem.elements_per_line={a.elements_per_line}",
                                     f"rig.carriage_mass_kg={mass}", f"duration_s={a.duration}",
                                     "reference.enabled=false", *a.set])
        wall = time.perf_counter()
        r = HybridRun(s).run()
        out = {"mass_kg": mass, "stable": r.outcome == "completed", "trip_time_s": r.trip_time_s,
               "trip_cause": r.trip_cause, "wall_s": time.perf_counter() - wall}
        print(json.dumps(out), flush=True)
        return out

    result, probes = bisect_critical_mass(probe, a.lo, a.hi, a.tol)
    print(json.dumps({"elements_per_line": a.elements_per_line, **result}), flush=True)


if __name__ == "__main__":
    main()
