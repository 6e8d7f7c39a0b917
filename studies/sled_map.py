"""The stability boundary of a lab's own rig (issue 29): the hand-written one-spring sled of
tests/packages/sled (studies/sled_map.toml). The twin's critical sled mass at each link
latency, by bisection on decay probes, beside the linear model's on the actuation identified
on the sled's own twin (rthmt_mj/design/actuation.py). What the model is held to on a rig
that is not the thesis'."""
from __future__ import annotations

import json
import tempfile
from pathlib import Path

from studies._common import bracket, fmt, table

SCENARIO = Path(__file__).with_name("sled_map.toml")


def run(out_dir: Path) -> dict:
    from rthmt_mj.run import run_file

    with tempfile.TemporaryDirectory() as tmp:
        _, summary = run_file(SCENARIO, [], out_dir=tmp)
    summary = json.loads(json.dumps(summary))
    m = summary["metrics"]
    rows, values = [], []
    for c in m["critical_mass"]:
        values.append({k: c[k] for k in ("latency_s", "twin_critical_mass_kg", "twin_bracket_kg",
                                         "model_critical_mass_kg", "error_pct")})
        rows.append([fmt(c["latency_s"] * 1e3, 0), bracket(c["twin_bracket_kg"]),
                     fmt(c["model_critical_mass_kg"], 1), fmt(c["error_pct"], 0)])
    render = {
        "critical_masses": table(["link latency ms", "twin: critical mass kg (bracket)",
                                  "linear model kg", "model - twin %"], rows),
        "max_error": f"{fmt(m['max_error_pct'], 0)} %",
    }
    return {"values": {"critical_mass": values, "max_error_pct": m["max_error_pct"],
                       "outcome": summary["outcome"]},
            "render": render}
