"""The stability boundary of a lab's own rig (issue 29): the hand-written one-spring sled of
tests/packages/sled (studies/sled_map.toml). The twin's critical sled mass at each link
latency, by bisection on kicked probes of the sled at rest, beside the linear model's on the
actuation identified on the sled's own twin (rthmt_mj/design/actuation.py). What the model is
held to on a rig that is not the thesis'. The latencies are bisected side by side, one
process each (a bisection's probes follow one another; the latencies do not depend on each
other): the map's result is the one a single `rthmt run studies/sled_map.toml` gives."""
from __future__ import annotations

import json
import tempfile
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context
from pathlib import Path

from studies._common import bracket, fmt, table

SCENARIO = Path(__file__).with_name("sled_map.toml")


def _map_at(latency_s: float) -> dict:
    """The map's summary at one latency (a worker process)."""
    from rthmt_mj.run import run_file

    with tempfile.TemporaryDirectory() as tmp:
        _, summary = run_file(SCENARIO, [f"map.latencies_s=[{latency_s!r}]"], out_dir=tmp)
    return json.loads(json.dumps(summary))


def run(out_dir: Path) -> dict:
    from rthmt_mj.scenario import load_scenario

    latencies = [float(v) for v in load_scenario(SCENARIO).map.latencies_s]
    with ProcessPoolExecutor(len(latencies), mp_context=get_context("spawn")) as pool:
        parts = list(pool.map(_map_at, latencies))
    outcome = "completed" if all(p["outcome"] == "completed" for p in parts) else "failed"
    rows, values = [], []
    for part in parts:
        for c in part["metrics"]["critical_mass"]:
            values.append({k: c[k] for k in ("latency_s", "twin_critical_mass_kg",
                                             "twin_bracket_kg", "model_critical_mass_kg",
                                             "error_pct")})
            rows.append([fmt(c["latency_s"] * 1e3, 0), bracket(c["twin_bracket_kg"]),
                         fmt(c["model_critical_mass_kg"], 1), fmt(c["error_pct"], 0)])
    errors = [abs(v["error_pct"]) for v in values if v["error_pct"] is not None]
    max_error = max(errors) if errors else None
    render = {
        "critical_masses": table(["link latency ms", "twin: critical mass kg (bracket)",
                                  "linear model kg", "model - twin %"], rows),
        "max_error": f"{fmt(max_error, 0)} %",
    }
    return {"values": {"critical_mass": values, "max_error_pct": max_error,
                       "outcome": outcome},
            "render": render}
