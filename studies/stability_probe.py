"""Single probes of a stability map's twin (rthmt_mj.procedures.rthmt.probe_stable on
rthmt_mj/scenarios/stability_map.toml, or the map scenario given by --scenario): one JSON
line per MASS:LATENCY with stable, completed, oscillation_rms_n, trip_time_s (and the kicked
growth with map.criterion = "growth"). Used where a whole bisection does not fit the time,
and to scan a mass grid at a latency (is the bisection's probe monotone in the mass?).

    python -m studies.stability_probe 13:0.032 14:0.032 [--scenario FILE] [--set KEY=VALUE ...]
"""
import json
import sys
from pathlib import Path

from studies import ROOT

from rthmt_mj.procedures.rthmt import probe_stable  # noqa: E402
from rthmt_mj.scenario import load_scenario  # noqa: E402

OPTIONS = ("--set", "--scenario")

if __name__ == "__main__":
    args = sys.argv[1:]
    sets = [args[i + 1] for i, a in enumerate(args) if a == "--set"]
    given = [args[i + 1] for i, a in enumerate(args) if a == "--scenario"]
    cells = [a for i, a in enumerate(args)
             if a not in OPTIONS and (i == 0 or args[i - 1] not in OPTIONS)]
    path = Path(given[-1]) if given else ROOT / "rthmt_mj" / "scenarios" / "stability_map.toml"
    s = load_scenario(path, sets)
    for cell in cells:
        mass, latency = map(float, cell.split(":"))
        print(json.dumps(probe_stable(s, mass, latency, s.map.duration_s)), flush=True)
