"""The twin's critical mass of a scenario at its own link latency, by bisection on short RTHMT
runs (rthmt_mj.procedures.rthmt: stable = completes without a trip), to set beside the design
check's "floater mass / critical mass" line.

    python -m studies.bisect_design rthmt_mj/scenarios/rthmt_regular.toml [DURATION_S] [LO HI TOL]

Registered as the study design_critical_mass (``run``): rthmt_regular with the defaults below.
"""
import json
import sys
from pathlib import Path

from rthmt_mj.procedures.rthmt import bisect_critical_mass, probe_stable
from rthmt_mj.scenario import load_scenario

# 10 s probes from 0.25 to 15 kg to 0.25 kg [choice: the probe's length that a runaway at the
# shipped 2 ms latency trips within, the stability map's own mass range]
DURATION_S, LO_KG, HI_KG, TOL_KG = 10.0, 0.25, 15.0, 0.25


def bisect(s, duration, lo, hi, tol, echo=False):
    def probe(mass):
        p = probe_stable(s, mass, s.link.latency_s, duration)
        if echo:
            print(json.dumps(p), flush=True)
        return p

    result, probes = bisect_critical_mass(probe, lo, hi, tol)
    return result, probes


def run(out_dir: Path) -> dict:
    from rthmt_mj.design.check import design_check
    from rthmt_mj.shipped import SCENARIOS_DIR
    from studies._common import bracket, fmt, table

    s = load_scenario(SCENARIOS_DIR / "rthmt_regular.toml")
    twin, probes = bisect(s, DURATION_S, LO_KG, HI_KG, TOL_KG)
    line = next(ln for ln in design_check(s)["lines"]
                if ln["quantity"] == "floater mass / critical mass")
    design_kg = s.rig.carriage_mass_kg / line["value"]
    crit = twin["critical_mass_kg"]
    err = "-" if crit is None else f"{100 * (design_kg - crit) / crit:+.1f} %"
    return {"values": {"twin": twin, "probes": probes, "design_kg": design_kg},
            "render": {"table": table(
                ["scenario (its own latency)", "design check [kg]",
                 f"twin, bisection of {DURATION_S:g} s probes [kg]", "bracket [kg]", "error"],
                [[s.name, fmt(design_kg, 2), fmt(crit, 2), bracket(twin["bracket_kg"], 2),
                  err]])}}


if __name__ == "__main__":
    sc = load_scenario(sys.argv[1])
    duration = float(sys.argv[2]) if len(sys.argv) > 2 else DURATION_S
    lo, hi, tol = (float(v) for v in sys.argv[3:6]) if len(sys.argv) > 5 else (LO_KG, HI_KG, TOL_KG)
    result, _ = bisect(sc, duration, lo, hi, tol, echo=True)
    print(json.dumps({"scenario": sc.name, "duration_s": duration, **result}))
