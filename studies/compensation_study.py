"""The delay compensators of docs/explanation/compensation.md on the regular sea: J1, J2, J4
and J1's parts with each switched on (none; (a) the surge predictor; (b) the drive's
feed-forward; (c) the adaptive compensator; (a)+(b)), short runs of the shipped
rthmt_regular (its first 20 s), and the drive's lag that (b) inverts, identified as the doc
says from a drive_sine run with the RTHMT tuning, beside the key it was written into."""
from __future__ import annotations

import math
from pathlib import Path

from studies._common import fmt, run_shipped, table

SCENARIO = "rthmt_regular"
SHORT = ["duration_s=20"]
CASES = {
    "none": [],
    "(a) surge predictor": ["rthmt.delay_compensation=true"],
    "(b) drive feed-forward": ["rthmt.drive_feedforward=true"],
    "(c) adaptive compensator": ["rthmt.adaptive_compensation=true"],
    "(a) + (b)": ["rthmt.delay_compensation=true", "rthmt.drive_feedforward=true"],
}


def identified_drive_lag() -> dict:
    """The mooring drive's lag on the 2 s sine with the RTHMT tuning, and the first-order
    time constant of the same phase lag, tau = tan(w lag) / w."""
    from rthmt_mj.scenario import load_scenario
    from rthmt_mj.shipped import SCENARIOS_DIR

    summary = run_shipped("drive_sine", ['drive.tuning="rthmt"'])
    lag_s = summary["metrics"]["lag_ms"] * 1e-3
    s = load_scenario(SCENARIOS_DIR / "drive_sine.toml", ['drive.tuning="rthmt"'])
    w = 2 * math.pi / s.sine.period_s
    kv, _ = s.drive.resolved()
    key = load_scenario(SCENARIOS_DIR / f"{SCENARIO}.toml", []).rthmt.drive_lag_s
    return {"lag_ms": lag_s * 1e3, "tau_ms": math.tan(w * lag_s) / w * 1e3,
            "inverse_kv_ms": 1e3 / kv, "key_ms": key * 1e3, "period_s": s.sine.period_s}


def run(out_dir: Path) -> dict:
    rows, values = [], {}
    for label, overrides in CASES.items():
        summary = run_shipped(SCENARIO, [*SHORT, *overrides])
        m = summary["metrics"]
        parts = m.get("lag_parts_ms") or {}
        values[label] = {"outcome": summary["outcome"], "J1_ms": m.get("J1_ms"),
                         "J2_pct": m.get("J2_pct"), "J4_pct": m.get("J4_pct"),
                         "lag_parts_ms": parts}
        rows.append([label, summary["outcome"], fmt(m.get("J1_ms")), fmt(m.get("J2_pct")),
                     fmt(m.get("J4_pct")), fmt(parts.get("desired_to_command")),
                     fmt(parts.get("command_to_spring")), fmt(parts.get("spring_to_ring"))])
    drive = identified_drive_lag()
    values["drive_identification"] = drive
    return {"values": values, "render": {
        "table": table(["compensation (rthmt_regular, first 20 s)", "outcome", "J1 ms", "J2 %",
                        "J4 %", "link part ms", "drive part ms", "ring part ms"], rows),
        "drive": table(["drive_sine, RTHMT tuning", "value"], [
            [f"lag behind its set point on the {drive['period_s']:g} s sine [ms]",
             fmt(drive["lag_ms"], 2)],
            ["first-order time constant of that phase lag, tan(w lag)/w [ms]",
             fmt(drive["tau_ms"], 1)],
            ["the position loop's 1/Kv [ms]", fmt(drive["inverse_kv_ms"], 1)],
            ["`rthmt.drive_lag_s`, the key (b) uses [ms]", fmt(drive["key_ms"], 1)]])}}
