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
rthmt_mj/scenarios/stability_map.toml). Writes comparison.json, comparison.md and
actuation_bode.png in DIR. The force concept's loop gains are each package's: the dry
rig's calibrated Ki 20 1/s, the hull's Ki 6.9 1/s (rigs/hull/rig.toml [defaults.actuation], a
design choice, docs/explanation/actuation.md). The critical mass is not measured on the hull: the probe
varies the floater's mass, and a hull's is its displacement.
"""
from __future__ import annotations

import argparse
import json
import math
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


RTHMT_SHORT_S = 20.0  # the registered study's RTHMT run: the regular sea's first 20 s


def _bandwidth(v, at_5hz: str) -> str:
    """A bandwidth: "> 5 (its gain or phase at 5 Hz)" without a crossing up to 5 Hz, "< 0.05"
    with one already at the lowest frequency."""
    return f"> 5 ({at_5hz} at 5 Hz)" if v is None else "< 0.05" if v == 0.0 else f"{v:.2f}"


def run_dry(out_dir: Path) -> dict:
    """The registered study (rthmt study run actuation_dry): the three concepts on the dry
    rig, both qualification tests and a 20 s rthmt_regular run each (no critical mass: its
    bisection is the stability map's, too long for a study); the Bode plot into ``out_dir``."""
    from rthmt_mj.procedures.qualification import run_disturbance_rejection, run_load_tracking
    from rthmt_mj.run import run_file
    from rthmt_mj.scenario import load_scenario

    import tempfile

    from studies._common import table as md_table

    sc = ROOT / "rthmt_mj" / "scenarios"
    rows, out, values = [], [], {}
    for concept in CONCEPTS:
        act = [f'rig.actuation="{concept}"']
        row = {"concept": concept, "floater": "dry"}
        row["load_tracking"], _ = run_load_tracking(load_scenario(sc / "load_tracking.toml", act))
        row["load_tracking_default_tuning_0p5hz"], _ = run_load_tracking(load_scenario(
            sc / "load_tracking.toml", act + ['drive.tuning="default"',
                                              "qualification.frequencies_hz=[0.5]"]))
        row["disturbance_rejection"], _ = run_disturbance_rejection(
            load_scenario(sc / "disturbance_rejection.toml", act))
        with tempfile.TemporaryDirectory() as tmp:
            _, summary = run_file(sc / "rthmt_regular.toml",
                                  act + [f"duration_s={RTHMT_SHORT_S}"], out_dir=tmp, report=False)
        m = summary["metrics"]
        row["rthmt"] = {"outcome": summary["outcome"],
                        **{k: m.get(k) for k in ("J1_ms", "J2_pct", "J4_pct")}}
        rows.append(row)
        lt, dr = row["load_tracking"], row["disturbance_rejection"]
        lag = next(b["true_lag_ms"] for b in lt["bode"] if b["frequency_hz"] == 0.5)
        drive = row["load_tracking_default_tuning_0p5hz"].get("drive_position_lag_ms")
        at5 = lt["bode"][-1]
        gain5 = 20 * math.log10(at5["true_gain"])
        values[concept] = {"bandwidth_3db_hz": lt["true_bandwidth_3db_hz"],
                           "bandwidth_10deg_hz": lt["true_bandwidth_10deg_hz"],
                           "force_lag_0p5hz_ms": lag, "drive_lag_0p5hz_ms": drive,
                           "gain_5hz_db": gain5, "phase_5hz_deg": at5["true_phase_deg"],
                           "disturbance_rms_n": dr["true_error_rms_n"],
                           "disturbance_peak_n": dr["true_error_peak_n"],
                           "line_min_tension_n": dr.get("line_min_tension_n"),
                           "rthmt": row["rthmt"]}
        r = row["rthmt"]
        out.append([LABELS[concept], _bandwidth(lt["true_bandwidth_3db_hz"], f"{gain5:+.1f} dB"),
                    _bandwidth(lt["true_bandwidth_10deg_hz"], f"{at5['true_phase_deg']:+.1f} deg"),
                    f"{lag:.1f}", "-" if drive is None else f"{drive:.1f}",
                    f"{dr['true_error_rms_n']:.3f} / {dr['true_error_peak_n']:.2f}",
                    "-" if dr.get("line_min_tension_n") is None
                    else f"{dr['line_min_tension_n']:.1f}",
                    r["outcome"], _n(r["J1_ms"]), _n(r["J2_pct"]), _n(r["J4_pct"])])
    plot(rows, out_dir / "actuation_bode.png")
    return {"values": values, "render": {"table": md_table(
        ["actuation (dry rig)", "-3 dB [Hz]", "10 deg [Hz]", "force lag at 0.5 Hz [ms]",
         "drive lag at 0.5 Hz, default tuning [ms]", "disturbance error RMS / peak [N]",
         "least line tension [N]", f"rthmt_regular, first {RTHMT_SHORT_S:g} s",
         "J1 [ms]", "J2 [%]", "J4 [%]"], out)}}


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
        plot(rows, out / "actuation_bode.png")
        print(md)
        return
    jobs = [(c, floater, out, a.tolerance_kg) for floater in a.floaters for c in CONCEPTS]
    with ProcessPoolExecutor(a.jobs) as pool:
        rows = list(pool.map(one, jobs))
    (out / "comparison.json").write_text(json.dumps(rows, indent=1, default=str))
    md = table(rows)
    (out / "comparison.md").write_text(md + "\n")
    plot(rows, out / "actuation_bode.png")
    print(md)


if __name__ == "__main__":
    main()
