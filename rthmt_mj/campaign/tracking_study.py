"""What optical tracking does to the loop (issue 21, item 4): the hull in waves and its RTHMT
decay with the carriage encoder and with tracking at 25, 100 and 400 Hz, with and without
the PLC's filter. J1, J2, J4 from each run; the stability margin from the linear delay model
(rthmt_mj/loop/stability.py) with the sensor's delay in the loop: the critical mass at this
delay, and the extra delay the hull (mass + surge added mass) stands before the model goes
unstable, found by bisection on that model (not by time-domain runs).

    python -m rthmt_mj.campaign.tracking_study --out /tmp/study [--duration 20]
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

from ..loop import stability
from ..run import run_file
from ..scenario import load_scenario

SCENARIOS = Path(__file__).resolve().parents[2] / "scenarios"
CASES = {"in waves": "rthmt_in_water.toml", "RTHMT decay": "rthmt_decay_in_water.toml"}


def variants():
    yield "encoder", ["tracking.sensor=\"encoder\""]
    for rate in (25, 100, 400):
        for filt in (True, False):
            yield (f"tracking {rate} Hz, filter {'on' if filt else 'off'}",
                   ["tracking.sensor=\"tracking\"", f"tracking.frame_rate_hz={rate}.0",
                    f"tracking.filter={'true' if filt else 'false'}"])


def floater_mass_kg(s) -> float:
    """The floater's mass with its surge added mass (the hull's), as the loop feels it."""
    from ..rig.model import RigModel
    from ..scaling import for_scenario

    mdl = RigModel(s.rig, water=s.water, scales=for_scenario(s), seed=s.seed)
    return s.rig.carriage_mass_kg + (mdl.hydro.added_mass_surge_kg if mdl.hydro else 0.0)


def loop_latency_s(s) -> float:
    """The link's latency plus the surge sensor's delay (frame latency, hold, filter): the
    linear model's link chain sees the sensor as latency in front of the FEM."""
    from ..loop.tracking import sensor_delay_s

    return s.link.latency_s + sensor_delay_s(s)


def delay_margin_s(s, fem_model, mass_kg: float) -> float:
    """Extra loop delay (s) before the linear model's critical mass reaches ``mass_kg``."""
    base = loop_latency_s(s)
    if stability.critical_mass(s, fem_model, base) >= mass_kg:
        return 0.0
    lo, hi = 0.0, 2.0
    if stability.critical_mass(s, fem_model, base + hi) < mass_kg:
        return hi
    for _ in range(30):
        mid = 0.5 * (lo + hi)
        if stability.critical_mass(s, fem_model, base + mid) < mass_kg:
            lo = mid
        else:
            hi = mid
    return lo


def main(argv=None) -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--out")
    ap.add_argument("--table", nargs="+", metavar="ROWS_JSON",
                    help="only print the table of finished studies' rows.json")
    ap.add_argument("--duration", type=float, default=None, help="s; default: the scenario's")
    ap.add_argument("--case", choices=list(CASES), action="append")
    ap.add_argument("--only", action="append", metavar="TEXT",
                    help="only the sensor variants whose name contains TEXT (repeatable)")
    args = ap.parse_args(argv)
    if args.table:
        print(table_from(args.table))
        return 0
    if not args.out:
        ap.error("--out is required")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    fem_model = None
    for case in args.case or CASES:
        path = SCENARIOS / CASES[case]
        for name, sets in variants():
            if args.only and not any(o in name for o in args.only):
                continue
            if args.duration is not None:
                sets = sets + [f"duration_s={args.duration}"]
            s = load_scenario(path, sets)
            if fem_model is None:
                fem_model = stability.fem_stiffness(s)
            folder = out / f"{path.stem}_{name.replace(' ', '_').replace(',', '')}"
            _, summary = run_file(path, sets, out_dir=folder, report=False)
            m = summary["metrics"]
            mass = floater_mass_kg(s)
            row = {"case": case, "sensor": name, "outcome": m.get("outcome"),
                   "trip_cause": m.get("trip_cause"), "J1_ms": m.get("J1_ms"),
                   "J2_pct": m.get("J2_pct"), "J4_pct": m.get("J4_pct"),
                   "damping_ratio": m.get("damping_ratio"),
                   "reference_damping_ratio": m.get("reference_damping_ratio"),
                   "loop_delay_ms": 1e3 * stability.effective_delay_s(s),
                   "critical_mass_kg": stability.critical_mass(s, fem_model,
                                                               loop_latency_s(s)),
                   "mass_kg": mass,
                   "delay_margin_ms": 1e3 * delay_margin_s(s, fem_model, mass)}
            rows.append(row)
            print(json.dumps(row), flush=True)
            (out / "rows.json").write_text(json.dumps(rows, indent=1))
    print(table(rows))
    return 0


def _f(v, fmt):
    return "-" if v is None else format(v, fmt)


def table(rows) -> str:
    """The markdown table of docs/optical-tracking.md from the study's rows."""
    lines = ["| case | surge sensor | outcome | J1 (ms) | J2 (%) | J4 (%) | damping ratio (reference) | "
             "loop delay (ms) | critical mass (kg) |", "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        out = r["outcome"] if r["outcome"] == "completed" else f"{r['outcome']}: {r['trip_cause']}"
        lines.append(f"| {r['case']} | {r['sensor']} | {out} | {_f(r['J1_ms'], '.1f')} | "
                     f"{_f(r.get('J2_pct'), '.3g')} | {_f(r.get('J4_pct'), '.3g')} | "
                     f"{_f(r.get('damping_ratio'), '.3f')} ({_f(r.get('reference_damping_ratio'), '.3f')}) | "
                     f"{r['loop_delay_ms']:.1f} | "
                     f"{r['critical_mass_kg']:.2f} |")
    return "\n".join(lines)


def table_from(paths) -> str:
    rows = []
    for p in paths:
        found = json.loads(Path(p).read_text())
        for r in found:  # rows written before the reference's damping was kept
            if "reference_damping_ratio" not in r:
                name = r["sensor"].replace(" ", "_").replace(",", "")
                summary = next(Path(p).parent.glob(f"*_{name}/summary.json"))
                r["reference_damping_ratio"] = json.loads(summary.read_text())["metrics"].get(
                    "reference_damping_ratio")
        rows += found
    return table(rows)


if __name__ == "__main__":
    raise SystemExit(main())
