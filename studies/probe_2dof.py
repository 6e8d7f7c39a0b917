"""One 12 s probe of rthmt_mj/scenarios/rthmt_2dof.toml at a mesh and carriage mass (issue 14 item 9).

    python -m studies.probe_2dof ELEMENTS_PER_LINE MASS_KG
"""
import json
import sys
import time
from pathlib import Path

from rthmt_mj.loop.hybrid import HybridRun
from rthmt_mj.scenario import load_scenario

SCENARIO = Path(__file__).resolve().parents[1] / "rthmt_mj" / "scenarios" / "rthmt_2dof.toml"

if __name__ == "__main__":
    n, mass = int(sys.argv[1]), float(sys.argv[2])
    s = load_scenario(SCENARIO, [f"fem.elements_per_line={n}", f"rig.carriage_mass_kg={mass}",
                                 "duration_s=12", "reference.enabled=false"])
    wall = time.perf_counter()
    r = HybridRun(s).run()
    print(json.dumps({"elements_per_line": n, "mass_kg": mass, "outcome": r.outcome,
                      "trip_time_s": r.trip_time_s, "trip_cause": r.trip_cause,
                      "wall_s": time.perf_counter() - wall}))
