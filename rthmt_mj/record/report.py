"""report.png of a run folder, made from the stored time series and summary.json."""
from __future__ import annotations

import json
from pathlib import Path


from .timeseries import read_timeseries


def _panels(kind: str):
    """(title, [(column, label)], y label) per panel, by scenario kind."""
    surge = ("Carriage surge (encoder)", [("surge_m", "surge")], "m")
    rings = ("Spring forces", [("spring_left_n", "left spring"), ("ring_left_n", "left force ring"),
                               ("spring_right_n", "right spring"), ("ring_right_n", "right force ring")], "N")
    drives = ("Drives: set point and actual", [("target_left_m", "left set point"),
                                               ("drive_left_m", "left actual"),
                                               ("target_right_m", "right set point"),
                                               ("drive_right_m", "right actual")], "m")
    pull = ("Pull / tow force on the carriage", [("external_force_n", "force ring on the rope"),
                                                 ("friction_bound_n", "friction limit in force")], "N")
    force = ("Drive forces", [("drive_left_force_n", "left"), ("drive_right_force_n", "right")], "N")
    return {
        "decay": [surge, rings, drives],
        "friction_static": [surge, pull],
        "friction_kinetic": [surge, ("Carriage velocity", [("carriage_velocity_m_per_s", "velocity")], "m/s"), pull],
        "drive_sine": [drives, force],
        "drive_step": [drives, force],
        "rthmt_2dof": [("Carriage (encoders)", [("surge_m", "surge"), ("sway_m", "sway")], "m"),
                       ("Mooring force: FEM command and springs", [
                           ("force_command_x_n", "x command"), ("force_achieved_x_n", "x springs"),
                           ("force_command_y_n", "y command"), ("force_achieved_y_n", "y springs")], "N"),
                       ("Drives", [("drive_left_m", "left"), ("drive_right_m", "right"),
                                   ("drive_front_m", "front"), ("drive_back_m", "back")], "m")],
    }.get(kind, [surge, rings, drives])


def _rthmt_report(run_dir: Path, summary: dict, table, plt):
    t = table.column("t_s").to_numpy()
    col = lambda name: table.column(name).to_numpy()  # noqa: E731
    m = summary["metrics"]
    sc = summary["scenario"]
    floater = "hull" if sc["rig"].get("model") == "hull_in_water.xml" else "carriage"
    force_scale = sc.get("scale", {}).get("force", 34.0)
    fig, axes = plt.subplots(5, 1, figsize=(11, 15),
                             gridspec_kw={"height_ratios": [3, 3, 3, 2, 1.8]})
    ax = axes[0]
    ax.plot(t, col("surge_m"), lw=1, label=f"{floater} surge (encoder)")
    ref = run_dir / "reference.parquet"
    if ref.exists():
        import pyarrow.parquet as pq

        r = pq.read_table(ref)
        ax.plot(r.column("t_s").to_numpy(), r.column("surge_m").to_numpy(), lw=1, ls="--",
                label="numerical reference (ideal actuators, no friction, no delay)")
    ax.set_title("Surge, model scale")
    ax.set_ylabel("m")
    ax = axes[1]
    ax.plot(t, col("force_command_n"), lw=1, label=f"FEM force / {force_scale:g}^3 (command)")
    ax.plot(t, col("ring_mooring_n"), lw=1, label="spring force, force rings (mooring part)")
    ax.plot(t, col("force_achieved_n"), lw=0.8, alpha=0.7, label="spring force, true")
    ax.set_title(f"Mooring force on the {floater}: FEM against springs")
    ax.set_ylabel("N")
    ax = axes[2]
    ax.plot(t, col("target_left_m"), lw=1, label="mooring drive set point")
    ax.plot(t, col("drive_left_m"), lw=1, label="mooring drive actual")
    ax.plot(t, col("target_right_m"), lw=1, label="environmental drive set point")
    ax.plot(t, col("drive_right_m"), lw=1, label="environmental drive actual")
    ax.set_title("Drives: set point against actual position")
    ax.set_ylabel("m")
    ax = axes[3]
    ax.plot(t, col("link_delay_ms"), lw=0.8, label="delay of the force in hand")
    ax.set_title("Link: delay of each FEM force when it reached the PLC")
    ax.set_ylabel("ms")
    for a in axes[:4]:
        a.grid(alpha=0.3)
        a.legend(loc="upper right", fontsize=8)
        if m.get("trip_time_s") is not None:
            a.axvline(m["trip_time_s"], color="red", lw=1)
    axes[3].set_xlabel("time [s], model scale")
    ax = axes[4]
    ax.axis("off")
    keys = ("outcome", "trip_cause", "trip_time_s", "J1_ms", "J2_pct", "J3_pct", "J4_pct", "J5_pct",
            "link_delay_ms", "link_hold_ms", "damping_ratio", "reference_damping_ratio",
            "loop_real_time_factor")
    lines = [f"{summary['scenario']['name']} ({summary['scenario']['kind']}), "
             f"{summary['scenario']['rig']['carriage_mass_kg']} kg {floater}"]
    for key in keys:
        if key in m and m[key] is not None:
            v = m[key]
            v = f"{v:.4g}" if isinstance(v, float) else v
            lines.append(f"{key} = {v}")
    lines.append("J1 lag of the rings' force behind the desired (a fresh FEM along the carriage's "
                 "motion); J2/J3 std/peak force error, J4/J5 std/peak surge error against the "
                 "reference, in % (docs/criteria.md)")
    if m.get("outcome") == "tripped" and m.get("trip_time_s") is not None:
        # what the run's own time series show (rthmt_mj/record/trip_analysis.py)
        from .trip_analysis import classify_trip

        found = m.get("trip_analysis") or classify_trip(
            {c: col(c) for c in table.column_names}, m["trip_time_s"], m.get("trip_cause"),
            summary["scenario"], m.get("fem_error"))
        import textwrap

        lines += textwrap.wrap("Why it tripped: " + found["text"], 110)
    ax.text(0.0, 1.0, "\n".join(lines), va="top", family="monospace", fontsize=9)
    fig.tight_layout()
    return fig


def _table_report(run_dir: Path, summary: dict, plt):
    import pyarrow.parquet as pq

    kind = summary["scenario"]["kind"]
    fig, ax = plt.subplots(figsize=(9, 6))
    if kind == "pullout":
        r = pq.read_table(run_dir / "restoring.parquet")
        ax.plot(r.column("offset_full_m").to_numpy(), r.column("force_statics_full_n").to_numpy() / 1e3,
                "o-", label="rthmt fem restoring (statics)")
        ax.plot(r.column("offset_full_m").to_numpy(), r.column("force_pullout_full_n").to_numpy() / 1e3,
                "x--", label="pull-out through the PLC")
        ax.set_xlabel("surge offset, full scale [m]")
        ax.set_ylabel("restoring force [kN]")
        ax.set_title(f"Pull-out restoring curve (largest deviation "
                     f"{100 * summary['metrics']['max_deviation']:.2f} %)")
    else:
        r = pq.read_table(run_dir / "stability_map.parquet").to_pydict()
        for stable, pred, marker in ((True, True, "o"), (False, False, "x"), (True, False, "s"),
                                     (False, True, "^")):
            pts = [(m, lat) for m, lat, s_, p_ in zip(r["mass_kg"], r["latency_s"], r["stable"],
                                                  r["predicted_stable"]) if s_ == stable and p_ == pred]
            if pts:
                ax.scatter([p[1] * 1e3 for p in pts], [p[0] for p in pts], marker=marker, s=60,
                           label=f"twin {'stable' if stable else 'tripped'}, model "
                                 f"{'stable' if pred else 'unstable'}")
        boundary = summary["metrics"].get("boundary")
        if boundary:
            ax.plot([b[0] * 1e3 for b in boundary], [b[1] for b in boundary], "k-",
                    label="linearized delay model: critical mass")
        ax.set_xlabel("link latency [ms]")
        ax.set_ylabel("carriage mass [kg]")
        ax.set_title(f"Stability map (agreement {100 * summary['metrics']['agreement']:.0f} %)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def make_report(run_dir: str | Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    run_dir = Path(run_dir)
    summary = json.loads((run_dir / "summary.json").read_text())
    kind = summary["scenario"]["kind"]
    if kind in ("pullout", "stability_map"):
        return _save(_table_report(run_dir, summary, plt), run_dir, plt)
    table = read_timeseries(run_dir)
    if kind == "rthmt":
        return _save(_rthmt_report(run_dir, summary, table, plt), run_dir, plt)
    t = table.column("t_s").to_numpy()
    panels = _panels(kind)
    fig, axes = plt.subplots(len(panels) + 1, 1, figsize=(11, 3.0 * (len(panels) + 1)),
                             gridspec_kw={"height_ratios": [3] * len(panels) + [1.6]})
    ref_path = run_dir / "reference.parquet"
    ref = None
    if kind == "rthmt_2dof" and ref_path.exists():
        import pyarrow.parquet as pq

        ref = pq.read_table(ref_path)
    for i, (ax, (title, columns, unit)) in enumerate(zip(axes, panels)):
        for column, label in columns:
            ax.plot(t, table.column(column).to_numpy(), label=label, lw=1)
        if ref is not None and i == 0:  # the carriage against its numerical reference
            for column in ("surge_m", "sway_m"):
                ax.plot(ref.column("t_s").to_numpy(), ref.column(column).to_numpy(), lw=0.8,
                        ls="--", label=f"{column[:-2]}, numerical reference")
        ax.set_title(title)
        ax.set_ylabel(unit)
        ax.grid(alpha=0.3)
        ax.legend(loc="upper right", fontsize=8)
    axes[-2].set_xlabel("time [s], model scale")
    ax = axes[-1]
    ax.axis("off")
    lines = [f"{summary['scenario']['name']} ({kind}): {summary['outcome']}"]
    for key, value in summary["metrics"].items():
        if isinstance(value, list):
            value = "[" + ", ".join(f"{v:.4f}" if isinstance(v, float) else str(v)
                                    for v in value[:8]) + (" ..." if len(value) > 8 else "") + "]"
        elif isinstance(value, float):
            value = f"{value:.4g}"
        lines.append(f"{key} = {value}")
    for warning in summary.get("warnings", []):
        lines.append(f"warning: {warning}")
    ax.text(0.0, 1.0, "\n".join(lines), va="top", family="monospace", fontsize=9)
    fig.tight_layout()
    return _save(fig, run_dir, plt)


def _save(fig, run_dir: Path, plt) -> Path:
    out = run_dir / "report.png"
    tmp = run_dir / "report.tmp.png"
    fig.savefig(tmp, dpi=90)
    plt.close(fig)
    tmp.replace(out)
    return out


def make_html(run_dir: str | Path) -> Path:
    """report.html: the plots and the summary table on one self-contained page (the PNG is
    embedded), to mail to a colleague."""
    import base64
    import html

    run_dir = Path(run_dir)
    summary = json.loads((run_dir / "summary.json").read_text())
    png = run_dir / "report.png"
    if not png.exists():
        make_report(run_dir)
    image = base64.b64encode(png.read_bytes()).decode("ascii")
    rows = []
    flat = {k: v for k, v in summary.items() if k not in ("scenario", "metrics")}
    flat.update(summary.get("metrics", {}))
    for key, value in flat.items():
        if isinstance(value, float):
            value = f"{value:.6g}"
        elif isinstance(value, (list, dict)):
            value = json.dumps(value)[:300]
        rows.append(f"<tr><th>{html.escape(str(key))}</th><td>{html.escape(str(value))}</td></tr>")
    sc = summary["scenario"]
    params = "".join(f"<tr><th>{html.escape(k)}</th><td>{html.escape(json.dumps(v))}</td></tr>"
                     for k, v in sc.items() if not isinstance(v, dict))
    title = html.escape(f"{sc.get('name') or sc['kind']} — {summary.get('outcome', '')}")
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{title}</title>
<style>body{{font-family:sans-serif;margin:2em;max-width:1100px}}
table{{border-collapse:collapse}}th,td{{border:1px solid #ccc;padding:3px 8px;text-align:left;
font-size:13px}}th{{background:#f3f3f3}}img{{max-width:100%}}</style></head>
<body><h1>{title}</h1>
<p>{html.escape(sc.get('description', ''))}</p>
<h2>Plots</h2><img id="plots" alt="report plots" src="data:image/png;base64,{image}">
<h2>Summary</h2><table>{''.join(rows)}</table>
<h2>Scenario</h2><table>{params}</table>
<script>
window.addEventListener("load", function () {{
  var img = document.getElementById("plots");
  document.body.setAttribute("data-plots-shown", img.complete && img.naturalWidth > 0 ? "1" : "0");
}});
</script>
</body></html>
"""
    out = run_dir / "report.html"
    tmp = run_dir / "report.tmp.html"
    tmp.write_text(page, encoding="utf-8")
    tmp.replace(out)
    return out
