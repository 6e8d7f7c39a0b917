"""The stability boundary (docs/explanation/stability.md, VALIDATION L-08, L-09): the twin's
critical carriage mass at each link latency, by bisection on short runs of the shipped
stability_map scenario, beside the linear model's (rthmt_mj/design/stability.py). The twin's
masses are the reference the linear model is held to: recomputed here, never typed into a
test (tests/test_rthmt_loop.py reads this result, or runs this study when it is stale)."""
from __future__ import annotations

from pathlib import Path

from studies._common import bracket, fmt, run_shipped, table

SCENARIO = "stability_map"


def run(out_dir: Path) -> dict:
    summary = run_shipped(SCENARIO, out_dir=out_dir)
    m = summary["metrics"]
    rows, values = [], []
    for c in m["critical_mass"]:
        values.append({"latency_s": c["latency_s"],
                       "twin_critical_mass_kg": c["twin_critical_mass_kg"],
                       "twin_bracket_kg": c["twin_bracket_kg"],
                       "model_critical_mass_kg": c["model_critical_mass_kg"],
                       "model_no_friction_kg": c["model_no_friction_kg"],
                       "error_pct": c["error_pct"]})
        rows.append([fmt(c["latency_s"] * 1e3, 0), bracket(c["twin_bracket_kg"]),
                     fmt(c["model_critical_mass_kg"], 1), fmt(c["model_no_friction_kg"], 1),
                     fmt(c["error_pct"], 0)])
    render = {
        "critical_masses": table(["link latency ms", "twin: critical mass kg (bracket)",
                                  "linear model kg", "model, no friction kg",
                                  "model - twin %"], rows),
        "agreement": f"{fmt(100 * m['agreement'], 0)} %",
        "max_error": f"{fmt(m['max_error_pct'], 0)} %",
        "criterion": m["stability_criterion"],
    }
    return {"values": {"critical_mass": values, "agreement": m["agreement"],
                       "max_error_pct": m["max_error_pct"],
                       "friction_damping_n_s_per_m": m["friction_damping_n_s_per_m"],
                       "outcome": summary["outcome"]},
            "render": render}
