"""What optical tracking does to the loop (docs/explanation/optical-tracking.md), from
rthmt_mj/campaign/tracking_study.py's variants: the hull's RTHMT decay
(rthmt_decay_in_water) with the carriage encoder and with the tracker at each frame rate,
filter on and off: outcome, J1, J2, J4, the decay's damping ratio against its reference's,
the loop delay and the linear model's critical mass with the sensor's delay. Not here: the
twin's critical extra delay (its bisection, `python -m rthmt_mj.campaign.tracking_study`,
takes hours)."""
from __future__ import annotations

import tempfile
from pathlib import Path

from studies._common import fmt, table

CASE = "RTHMT decay"
# [choice: the decay's first 30 s: released at 4.6 s, its first overshoot (the damping
# ratio's) within them; the shipped 40 s add the later periods only]
DURATION_S = 30.0


def run(out_dir: Path) -> dict:
    from rthmt_mj.campaign import tracking_study as ts
    from rthmt_mj.design import stability
    from rthmt_mj.run import run_file
    from rthmt_mj.scenario import load_scenario

    path = ts.SCENARIOS / ts.CASES[CASE]
    rows, values, fem_model = [], {}, None
    for name, sets in ts.variants():
        sets = sets + [f"duration_s={DURATION_S}"]
        s = load_scenario(path, sets)
        if fem_model is None:
            fem_model = stability.fem_stiffness(s)
        with tempfile.TemporaryDirectory() as tmp:
            _, summary = run_file(path, sets, out_dir=tmp, report=False)
        r = ts._row(CASE, name, s, summary, fem_model)
        values[name] = r
        out = r["outcome"]
        if out != "completed":
            out = f"{out}: {r['trip_cause']} at {fmt(r.get('trip_time_s'), 1)} s"
        rows.append([name, out, fmt(r["J1_ms"]), fmt(r.get("J2_pct")), fmt(r.get("J4_pct")),
                     f"{fmt(r.get('damping_ratio'), 3)} ({fmt(r.get('reference_damping_ratio'), 3)})",
                     fmt(r["sensor_latency_ms"]), fmt(r["loop_delay_ms"]),
                     fmt(r["critical_mass_kg"], 2), fmt(r["mass_kg"], 0)])
    return {"values": values, "render": {"table": table(
        [f"surge sensor ({ts.CASES[CASE].removesuffix('.toml')}, first {DURATION_S:g} s)",
         "outcome", "J1 (ms)", "J2 (%)", "J4 (%)", "damping ratio (reference)",
         "sensor delay (ms)", "loop delay (ms)", "critical mass, linear model (kg)",
         "hull with its added mass (kg)"], rows)}}
