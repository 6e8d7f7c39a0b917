"""The twin's critical mass of a scenario at its own link latency, by bisection on short RTHMT
runs (rthmt_mj.procedures.rthmt: stable = completes without a trip), to set beside the design
check's "floater mass / critical mass" line.

    python -m studies.bisect_design rthmt_mj/scenarios/rthmt_regular.toml [DURATION_S] [LO HI TOL]
"""
import json
import sys

from rthmt_mj.procedures.rthmt import bisect_critical_mass, probe_stable
from rthmt_mj.scenario import load_scenario

if __name__ == "__main__":
    s = load_scenario(sys.argv[1])
    duration = float(sys.argv[2]) if len(sys.argv) > 2 else 10.0
    lo, hi, tol = (float(v) for v in sys.argv[3:6]) if len(sys.argv) > 5 else (0.25, 15.0, 0.25)

    def probe(mass):
        p = probe_stable(s, mass, s.link.latency_s, duration)
        print(json.dumps(p), flush=True)
        return p

    result, _ = bisect_critical_mass(probe, lo, hi, tol)
    print(json.dumps({"scenario": s.name, "duration_s": duration, **result}))
