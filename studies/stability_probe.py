"""Single probes of the stability map's twin (rthmt_mj.procedures.rthmt.probe_stable on
rthmt_mj/scenarios/stability_map.toml): one JSON line per MASS:LATENCY with stable, completed,
oscillation_rms_n and trip_time_s. Used where a whole bisection does not fit the time.

    python -m studies.stability_probe 13:0.032 14:0.032 [--set KEY=VALUE ...]
"""
import json
import sys

from studies import ROOT

from rthmt_mj.procedures.rthmt import probe_stable  # noqa: E402
from rthmt_mj.scenario import load_scenario  # noqa: E402

if __name__ == "__main__":
    args = sys.argv[1:]
    sets = [args[i + 1] for i, a in enumerate(args) if a == "--set"]
    cells = [a for i, a in enumerate(args) if a != "--set" and (i == 0 or args[i - 1] != "--set")]
    s = load_scenario(ROOT / "rthmt_mj" / "scenarios" / "stability_map.toml", sets)
    for cell in cells:
        mass, latency = map(float, cell.split(":"))
        print(json.dumps(probe_stable(s, mass, latency, s.map.duration_s)), flush=True)
