"""The actuation comparison of issue 18, one command:

    python -m studies.actuation_comparison [--out DIR] [--jobs N]

For each mooring actuation (rig.actuation: springs, the thesis' position through springs;
force; cable, rthmt_mj/rig/concept_package.py) on each floater (the dry rig's carriage,
rigs/dry; the hull in water, rigs/hull): the load tracking test (scenarios/load_tracking.toml:
-3 dB and 10 deg bandwidths of the mooring force on the held floater, interpolated between
the measured frequencies), the disturbance rejection test (scenarios/disturbance_rejection.toml:
force error RMS and peak), an RTHMT run (the dry rig: rthmt_mj/scenarios/rthmt_regular.toml; the hull:
the first minute of rthmt_mj/scenarios/rthmt_in_water.toml; J1, J2, J4 and J1's parts), and on the dry
rig the critical carriage mass by bisection at zero link latency (the stability map's probes,
rthmt_mj/scenarios/stability_map.toml). Writes comparison.json and comparison.md in DIR and
docs/explanation/actuation_comparison.png. The force concept's loop gains are each package's: the dry
rig's calibrated Ki 20 1/s, the hull's Ki 6.9 1/s (rigs/hull/rig.toml [defaults.actuation], a
design choice, docs/explanation/actuation.md). The critical mass is not measured on the hull: the probe
varies the floater's mass, and a hull's is its displacement.
"""
from __future__ import annotations

import argparse
import json
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

from studies import ROOT, hull_overrides
CONCEPTS = ("springs", "force", "cable")
LABELS = {"springs": "position through springs (thesis)", "force": "force-controlled drive",
          "cable": "cable-driven winch pair"}
# the hull in water (rthmt_mj/scenarios/rthmt_in_water.toml's rig, scale) for the qualification tests,
# held by a grip as stiff per kg as the dry test's (2e5 N/m, 2e3 N s/m on 15 kg)
HULL = hull_overrides()  # studies/hull.toml
HULL_RTHMT_S = 60.0  # rthmt_in_water.toml's first minute (its sea ramps in over 10 s)


def one(job) -> dict:
    concept, floater, out, tolerance_kg = job
    from rthmt_mj.procedures.qualification import run_disturbance_rejection, run_load_tracking
    from rthmt_mj.procedures.rthmt import bisect_critical_mass, probe_stable
    from rthmt_mj.run import run_file
    from rthmt_mj.scenario import load_scenario

    sc = ROOT / "rthmt_mj" / "scenarios"
    # the concept put onto the rig package (rthmt_mj/rig/concept_package.py)
    act = [f'rig.actuation="{concept}"']
    rig = act + (HULL if floater == "hull" else [])
    row = {"concept": concept, "floater": floater}
    s = load_scenario(sc / "load_tracking.toml", rig)
    row["load_tracking"], _ = run_load_tracking(s)
    # the thesis' 3 ms: the 2 s sine of 8.0.1 was measured with the default tuning
    s = load_scenario(sc / "load_tracking.toml", rig + ['drive.tuning="default"',
                                                        "qualification.frequencies_hz=[0.5]"])
    row["load_tracking_default_tuning_0p5hz"], _ = run_load_tracking(s)
    s = load_scenario(sc / "disturbance_rejection.toml", rig)
    row["disturbance_rejection"], _ = run_disturbance_rejection(s)
    keys = ("outcome", "trip_cause", "J1_ms", "J2_pct", "J4_pct", "lag_parts_ms")
    if floater == "dry":
        name, sets = "rthmt_regular", act
    else:
        name, sets = "rthmt_in_water", act + [f"duration_s={HULL_RTHMT_S}"]
    _, summary = run_file(sc / f"{name}.toml", sets, out_dir=out / f"{name}_{concept}",
                          report=False)
    row["rthmt"] = {"scenario": name, **{k: summary["metrics"].get(k) for k in keys}}
    row["critical_mass"] = None
    if floater == "dry":
        s = load_scenario(sc / "stability_map.toml", act)
        crit, probes = bisect_critical_mass(
            lambda mass: probe_stable(s, mass, 0.0, s.map.duration_s),
            s.map.mass_min_kg, s.map.mass_max_kg, tolerance_kg)
        row["critical_mass"] = crit
        row["critical_mass_probes"] = probes
    return row


def table(rows) -> str:
    def f(v, fmt="{:.2f}"):
        return "> 5 (range)" if v is None else "< 0.05 (range)" if v == 0.0 else fmt.format(v)

    out = ["| floater | actuation | -3 dB [Hz] | 10 deg [Hz] | force lag at 0.5 Hz [ms] | drive lag at 0.5 Hz [ms] (thesis 3) | disturbance error RMS / peak [N] | RTHMT run | J1 [ms] | J2 [%] | J4 [%] | critical mass at 0 ms [kg] |",
           "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lt, dr, rr = r["load_tracking"], r["disturbance_rejection"], r["rthmt"]
        lag = next(b["true_lag_ms"] for b in lt["bode"] if b["frequency_hz"] == 0.5)
        cm = r["critical_mass"]
        # the probe varies the floater's mass; a hull's is its displacement (docs/explanation/actuation.md)
        absent = "n/a: its mass is its displacement" if r["floater"] == "hull" else "not run"
        crit = absent if cm is None else (
            f"{cm['critical_mass_kg']:.2f}" if cm.get("critical_mass_kg") is not None
            else cm.get("note", "-"))
        drive = r["load_tracking_default_tuning_0p5hz"].get("drive_position_lag_ms")
        out.append(f"| {r['floater']} | {LABELS[r['concept']]} | "
                   f"{f(lt['true_bandwidth_3db_hz'])} | "
                   f"{f(lt['true_bandwidth_10deg_hz'])} | {lag:.1f} | "
                   f"{'-' if drive is None else f'{drive:.1f}'} | "
                   f"{dr['true_error_rms_n']:.3f} / {dr['true_error_peak_n']:.3f} | "
                   f"{rr['scenario']} | {_n(rr.get('J1_ms'))} | {_n(rr.get('J2_pct'))} | "
                   f"{_n(rr.get('J4_pct'))} | {crit} |")
    return "\n".join(out)


def _n(v):
    return "-" if v is None else (f"{v:.2f}" if isinstance(v, (int, float)) else str(v))


def plot(rows, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import math

    fig, (a0, a1) = plt.subplots(2, 1, figsize=(8, 7), sharex=True, layout="constrained")
    for r in rows:
        b = r["load_tracking"]["bode"]
        f = [x["frequency_hz"] for x in b]
        ls = "o-" if r["floater"] == "dry" else "s--"
        a0.semilogx(f, [20 * math.log10(x["true_gain"]) for x in b], ls,
                    label=f"{LABELS[r['concept']]}, {r['floater']}")
        a1.semilogx(f, [x["true_phase_deg"] for x in b], ls)
    for ax, lim, unit in ((a0, 3, "gain [dB]"), (a1, 10, "phase [deg]")):
        ax.axhline(lim, color="k", ls=":", lw=0.7)
        ax.axhline(-lim, color="k", ls=":", lw=0.7)
        ax.set_ylabel(unit)
        ax.grid(alpha=0.3, which="both")
    a1.set_xlabel("frequency, model scale [Hz]")
    a0.set_title("Load tracking: mooring force on the held floater / force commanded")
    a0.legend(fontsize=7)
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--out", default="/tmp/actuation_comparison")
    ap.add_argument("--jobs", type=int, default=3)
    ap.add_argument("--tolerance-kg", type=float, default=0.5)
    ap.add_argument("--floaters", nargs="+", default=["dry", "hull"], choices=["dry", "hull"])
    ap.add_argument("--table-only", action="store_true",
                    help="the table and plot again from DIR/comparison.json")
    a = ap.parse_args()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    if a.table_only:
        rows = json.loads((out / "comparison.json").read_text())
        md = table(rows)
        (out / "comparison.md").write_text(md + "\n")
        plot(rows, ROOT / "docs" / "actuation_comparison.png")
        print(md)
        return
    jobs = [(c, floater, out, a.tolerance_kg) for floater in a.floaters for c in CONCEPTS]
    with ProcessPoolExecutor(a.jobs) as pool:
        rows = list(pool.map(one, jobs))
    (out / "comparison.json").write_text(json.dumps(rows, indent=1, default=str))
    md = table(rows)
    (out / "comparison.md").write_text(md + "\n")
    plot(rows, ROOT / "docs" / "actuation_comparison.png")
    print(md)


if __name__ == "__main__":
    main()
