"""J1 where the achieved force may lead the desired one (issue 30: the one-sided search read
every lead as 0.00 ms): the cable concept on the dry rig, whose set point subtracts the
environmental spring's force as its ring reads it (a term in phase with the floater's
velocity), and the regular run with the delay compensation and the drive's feed-forward.
Short runs of the shipped regular scenario (20 s)."""
from __future__ import annotations

from pathlib import Path

from studies._common import fmt, run_shipped, table

SCENARIO = "rthmt_regular"
SHORT = ["duration_s=20"]
CASES = {
    "springs (the thesis' rig)": [],
    "cable concept": ['rig.actuation="cable"'],
    "force concept": ['rig.actuation="force"'],
    "(a) delay compensation + (b) drive feed-forward": [
        "rthmt.delay_compensation=true", "rthmt.drive_feedforward=true"],
}


def run(out_dir: Path) -> dict:
    rows, values = [], {}
    for label, overrides in CASES.items():
        summary = run_shipped(SCENARIO, [*SHORT, *overrides])
        m = summary["metrics"]
        parts = m.get("lag_parts_ms") or {}
        values[label] = {"outcome": summary["outcome"], "J1_ms": m.get("J1_ms"),
                         "J2_pct": m.get("J2_pct"), "lag_parts_ms": parts}
        rows.append([label, summary["outcome"], fmt(m.get("J1_ms")), fmt(m.get("J2_pct")),
                     fmt(parts.get("desired_to_command")), fmt(parts.get("command_to_spring")),
                     fmt(parts.get("spring_to_ring"))])
    return {"values": values,
            "render": {"table": table(["case", "outcome", "J1 ms", "J2 %", "link part ms",
                                       "actuation part ms", "ring part ms"], rows)}}
