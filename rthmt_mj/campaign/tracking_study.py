"""What optical tracking does to the loop (issue 21, item 4): the hull in waves and its RTHMT
decay with the carriage encoder and with tracking at 25, 100 and 400 Hz, with and without
the PLC's filter. J1, J2, J4 from each run. The stability margin two ways: the twin's
critical extra delay, by bisection on time-domain probes (extra link latency until a short
run trips, as the stability map bisects the mass), and the linear delay model's critical mass
(rthmt_mj/design/stability.py, the dry rig's loop, no hydrodynamics) with the sensor's delay.

    python -m rthmt_mj.campaign.tracking_study --out DIR [--duration S] [--probe-s 20]
        [--margin-tol-s 0.125] [--case ...] [--only TEXT]

The same command resumes: runs and margins already in DIR are kept.
"""
from __future__ import annotations

import argparse
import json
from pathlib import Path

from ..design import stability
from ..run import run_file
from ..scenario import load_scenario
from ..shipped import SCENARIOS_DIR

SCENARIOS = SCENARIOS_DIR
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


def probe_trips(s, extra_latency_s: float, duration_s: float) -> dict:
    """One short run of ``s`` (reference off) with ``extra_latency_s`` added to the link's
    latency: stable when it completes without a trip (the stability map's criterion,
    rthmt_mj/procedures/rthmt.py). The link watchdog is widened by the added latency (plus 0.5 s),
    so that the start-up wait for the first late force is not what trips."""
    import dataclasses

    from ..loop.hybrid import HybridRun

    latency = s.link.latency_s + extra_latency_s
    cycles = int(round((latency + 0.5) / s.cycle_s)) + s.rthmt.watchdog_cycles
    cell = dataclasses.replace(
        s, duration_s=duration_s,
        link=dataclasses.replace(s.link, latency_s=latency),
        rthmt=dataclasses.replace(s.rthmt, watchdog_cycles=cycles),
        reference=dataclasses.replace(s.reference, enabled=False))
    result = HybridRun(cell).run()
    return {"extra_latency_s": extra_latency_s, "stable": result.outcome == "completed",
            "trip_cause": result.trip_cause, "trip_time_s": result.trip_time_s}


def critical_extra_delay(s, duration_s: float, tol_s: float) -> dict:
    """Bisection on the extra link latency, from 0 to the scenario's bound on link.latency_s
    (rthmt_mj/scenario.py: MAX_LINK_S): the smallest extra delay (to ``tol_s``) at which a
    probe trips. ``critical_s`` None: stable at the bound (the margin is at least
    ``bracket_s[0]``) or unstable already at 0."""
    from ..scenario import MAX_LINK_S

    hi = MAX_LINK_S - s.link.latency_s
    probes = [probe_trips(s, hi, duration_s)]
    if probes[-1]["stable"]:
        return {"critical_s": None, "bracket_s": [hi, None], "probes": probes}
    probes.append(probe_trips(s, 0.0, duration_s))
    if not probes[-1]["stable"]:
        return {"critical_s": None, "bracket_s": [None, 0.0], "probes": probes}
    lo = 0.0
    while hi - lo > tol_s:
        mid = 0.5 * (lo + hi)
        probes.append(probe_trips(s, mid, duration_s))
        lo, hi = (mid, hi) if probes[-1]["stable"] else (lo, mid)
    return {"critical_s": 0.5 * (lo + hi), "bracket_s": [lo, hi], "probes": probes}


def _row(case, name, s, summary, fem_model) -> dict:
    m = summary["metrics"]
    return {"case": case, "sensor": name, "outcome": summary.get("outcome"),
            "trip_cause": summary.get("trip_cause"), "trip_time_s": summary.get("trip_time_s"),
            "J1_ms": m.get("J1_ms"), "J2_pct": m.get("J2_pct"), "J4_pct": m.get("J4_pct"),
            "damping_ratio": m.get("damping_ratio"),
            "reference_damping_ratio": m.get("reference_damping_ratio"),
            "loop_delay_ms": 1e3 * stability.effective_delay_s(s),
            "sensor_latency_ms": 1e3 * tracking_latency(s),
            "critical_mass_kg": stability.critical_mass(s, fem_model, loop_latency_s(s)),
            "mass_kg": floater_mass_kg(s)}


def tracking_latency(s) -> float:
    from ..loop.tracking import sensor_delay_s

    return sensor_delay_s(s)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out")
    ap.add_argument("--table", nargs="+", metavar="ROWS_JSON",
                    help="only print the table of finished studies' rows.json")
    ap.add_argument("--duration", type=float, default=None, help="s; default: the scenario's")
    ap.add_argument("--case", choices=list(CASES), action="append")
    ap.add_argument("--only", action="append", metavar="TEXT",
                    help="only the sensor variants whose name contains TEXT (repeatable)")
    ap.add_argument("--no-margin", action="store_true",
                    help="skip the time-domain bisection of the critical extra delay")
    ap.add_argument("--probe-s", type=float, default=20.0,
                    help="duration of each bisection probe (s, model scale)")
    ap.add_argument("--margin-tol-s", type=float, default=0.125,
                    help="bisection tolerance on the extra delay (s)")
    args = ap.parse_args(argv)
    if args.table:
        print(table_from(args.table))
        return 0
    if not args.out:
        ap.error("--out is required")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    rows_path = out / "rows.json"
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
            found = folder / "summary.json"
            if found.exists():  # the same command resumes: a finished run is kept
                summary = json.loads(found.read_text())
            else:
                _, summary = run_file(path, sets, out_dir=folder, report=False)
            row = _row(case, name, s, summary, fem_model)
            margin_path = folder / "margin.json"
            if margin_path.exists():
                row["margin"] = json.loads(margin_path.read_text())
            elif not args.no_margin:
                base = load_scenario(path, [x for x in sets if not x.startswith("duration_s")])
                row["margin"] = critical_extra_delay(base, args.probe_s, args.margin_tol_s)
                row["margin"].update(probe_s=args.probe_s, tol_s=args.margin_tol_s)
                margin_path.write_text(json.dumps(row["margin"], indent=1))
            rows.append(row)
            print(json.dumps(row), flush=True)
            rows_path.write_text(json.dumps(rows, indent=1))
    print(table(rows))
    return 0


def _f(v, fmt):
    return "-" if v is None else format(v, fmt)


def _margin(r) -> str:
    g = r.get("margin")
    if not g:
        return "-"
    lo, hi = g["bracket_s"]
    if g["critical_s"] is not None:
        return f"{1e3 * lo:.0f}-{1e3 * hi:.0f}"
    return f">= {1e3 * lo:.0f}" if lo is not None else "0 (trips)"


def table(rows) -> str:
    """The markdown table of docs/explanation/optical-tracking.md from the study's rows."""
    lines = ["| case | surge sensor | outcome | J1 (ms) | J2 (%) | J4 (%) | damping ratio "
             "(reference) | loop delay (ms) | critical extra delay, twin (ms) | "
             "critical mass, linear model (kg) |", "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        out = r["outcome"]
        if out != "completed":
            out = f"{out}: {r['trip_cause']} at {_f(r.get('trip_time_s'), '.1f')} s"
        lines.append(f"| {r['case']} | {r['sensor']} | {out} | {_f(r['J1_ms'], '.1f')} | "
                     f"{_f(r.get('J2_pct'), '.3g')} | {_f(r.get('J4_pct'), '.3g')} | "
                     f"{_f(r.get('damping_ratio'), '.3f')} ({_f(r.get('reference_damping_ratio'), '.3f')}) | "
                     f"{r['loop_delay_ms']:.1f} | {_margin(r)} | "
                     f"{r['critical_mass_kg']:.2f} |")
    return "\n".join(lines)


def table_from(paths) -> str:
    rows = []
    for p in paths:
        rows += json.loads(Path(p).read_text())
    return table(rows)


if __name__ == "__main__":
    raise SystemExit(main())
