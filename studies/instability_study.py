"""The light carriage's runaway (thesis 8.1.2: with a light carriage the loop runs away and
the software limit trips within seconds of the waves): the shipped instability scenario, 2 kg,
the thesis' RTHMT drive tuning; its trip, the oscillation before it (frequency, growth) as
rthmt_mj/record/trip_analysis.py finds it."""
from __future__ import annotations

from pathlib import Path

from studies._common import fmt, run_shipped, table

SCENARIO = "instability"


def run(out_dir: Path) -> dict:
    from rthmt_mj.scenario import load_scenario
    from rthmt_mj.shipped import SCENARIOS_DIR

    s = load_scenario(SCENARIOS_DIR / f"{SCENARIO}.toml", [])
    summary = run_shipped(SCENARIO, out_dir=out_dir, report=True)
    m = summary["metrics"]
    trip = m.get("trip_analysis") or {}
    trip_time = summary.get("trip_time_s")
    after_waves = None if trip_time is None else trip_time - s.rthmt.waves_s
    values = {"outcome": summary["outcome"], "trip_time_s": trip_time,
              "waves_start_s": s.rthmt.waves_s, "trip_after_waves_s": after_waves,
              "trip_cause": summary.get("trip_cause"), "carriage_mass_kg": s.rig.carriage_mass_kg,
              "frequency_hz": trip.get("frequency_hz"), "growth_per_s": trip.get("growth_per_s"),
              "J1_ms": m.get("J1_ms"), "drive_lag_ms": m.get("drive_lag_ms")}
    render = {"trip": table(["carriage kg", "outcome", "trip s after the waves", "cause",
                             "oscillation Hz", "growth 1/s"],
                            [[fmt(s.rig.carriage_mass_kg, 0), summary["outcome"],
                              fmt(after_waves), summary.get("trip_cause") or "-",
                              fmt(trip.get("frequency_hz"), 1), fmt(trip.get("growth_per_s"), 1)]])}
    return {"values": values, "render": render}
