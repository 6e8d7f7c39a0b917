"""report.png (and report.svg beside it) of a run folder, made from the stored time series
and summary.json; report.html, one page with both."""
from __future__ import annotations

import json
from pathlib import Path

from ..scaling import Scales
from .figure import legend_beside, mark_trip, pyplot, save_figure, text_panel, time_axes, wrap
from .report_rthmt import ENVIRONMENTAL, MOORING, rthmt_figure
from .timeseries import read_timeseries


def _panels(kind: str):
    """(title, [(column, label)], y label) per panel, by scenario kind."""
    surge = ("Carriage surge (encoder)", [("surge_m", "surge")], "surge [m]")
    rings = ("Spring forces", [("spring_left_n", "left spring"),
                               ("ring_left_n", "left force ring"),
                               ("spring_right_n", "right spring"),
                               ("ring_right_n", "right force ring")], "force [N]")
    drives = ("Drives: set point and actual", [("target_left_m", f"{MOORING}\nset point"),
                                               ("drive_left_m", f"{MOORING}\nactual"),
                                               ("target_right_m", f"{ENVIRONMENTAL}\nset point"),
                                               ("drive_right_m", f"{ENVIRONMENTAL}\nactual")],
              "position [m]")
    pull = ("Pull / tow force on the carriage", [("external_force_n", "force ring on the rope"),
                                                 ("friction_bound_n", "friction limit in force")],
            "force [N]")
    force = ("Drive forces", [("drive_left_force_n", MOORING),
                              ("drive_right_force_n", ENVIRONMENTAL)], "force [N]")
    velocity = ("Carriage velocity", [("carriage_velocity_m_per_s", "velocity")],
                "velocity [m/s]")
    return {
        "decay": [surge, rings, drives],
        "friction_static": [surge, pull],
        "friction_kinetic": [surge, velocity, pull],
        "drive_sine": [drives, force],
        "drive_step": [drives, force],
        "rthmt_2dof": [("Carriage (encoders)", [("surge_m", "surge"), ("sway_m", "sway")],
                        "position [m]"),
                       ("Mooring force: FEM command and springs", [
                           ("force_command_x_n", "x command"), ("force_achieved_x_n", "x springs"),
                           ("force_command_y_n", "y command"), ("force_achieved_y_n", "y springs")],
                        "force [N], model scale"),
                       ("Drives", [("drive_left_m", "surge mooring drive (left)"),
                                   ("drive_right_m", "surge environmental drive (right)"),
                                   ("drive_front_m", "sway mooring drive (front)"),
                                   ("drive_back_m", "sway environmental drive (back)")], "position [m]")],
    }.get(kind, [surge, rings, drives])


def _table_report(run_dir: Path, summary: dict, plt):
    import pyarrow.parquet as pq

    kind = summary["scenario"]["kind"]
    fig, ax = plt.subplots(figsize=(11, 6), layout="constrained")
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
    legend_beside(ax)
    return fig


def make_report(run_dir: str | Path) -> Path:
    """report.png and report.svg of a run folder."""
    plt = pyplot()
    run_dir = Path(run_dir)
    summary = json.loads((run_dir / "summary.json").read_text())
    kind = summary["scenario"]["kind"]
    if kind in ("pullout", "stability_map"):
        fig = _table_report(run_dir, summary, plt)
    elif kind in ("load_tracking", "disturbance_rejection"):
        from .report_qualification import qualification_figure

        fig = qualification_figure(run_dir, summary, plt)
    elif kind == "rthmt":
        fig = rthmt_figure(run_dir, summary, read_timeseries(run_dir), plt)
    else:
        fig = _panel_report(run_dir, summary, read_timeseries(run_dir), plt)
    return save_figure(fig, run_dir / "report.png")


def _panel_report(run_dir: Path, summary: dict, table, plt):
    kind = summary["scenario"]["kind"]
    sc = summary["scenario"]
    t = table.column("t_s").to_numpy()
    panels = _panels(kind)
    lines = [f"{sc.get('name')} ({kind}): {summary['outcome']}"]
    for key in ("trip_cause", "trip_time_s"):
        if summary.get(key) is not None:
            lines.append(f"{key} = {summary[key]}")
    for key, value in summary["metrics"].items():
        if isinstance(value, list):
            value = "[" + ", ".join(f"{v:.4g}" if isinstance(v, float) else str(v)
                                    for v in value[:8]) + (" ..." if len(value) > 8 else "") + "]"
        elif isinstance(value, float):
            value = f"{value:.4g}"
        lines.append(f"{key} = {value}")
    for warning in summary.get("warnings", []):
        lines.append(f"warning: {warning}")
    lines = wrap(lines)
    # a full-scale clock for the hybrid runs; the dry tests have none
    time_scale = Scales(**sc["scale"]).time if "scale" in sc else None
    fig = plt.figure(figsize=(12, 3.2 * len(panels) + 0.6 + 0.15 * len(lines)),
                     layout="constrained")
    grid = fig.add_gridspec(len(panels) + 1, 1,
                            height_ratios=[3] * len(panels) + [0.2 + 0.16 * len(lines)])
    axes = [fig.add_subplot(grid[i]) for i in range(len(panels) + 1)]
    ref_path = run_dir / "reference.parquet"
    ref = None
    if kind == "rthmt_2dof" and ref_path.exists():
        import pyarrow.parquet as pq

        ref = pq.read_table(ref_path)
    for i, (ax, (title, columns, unit)) in enumerate(zip(axes, panels)):
        for column, label in columns:
            if column not in table.column_names:  # a drive an actuation concept replaced
                continue
            ax.plot(t, table.column(column).to_numpy(), label=label, lw=1)
        if ref is not None and i == 0:  # the carriage against its numerical reference
            for column in ("surge_m", "sway_m"):
                ax.plot(ref.column("t_s").to_numpy(), ref.column(column).to_numpy(), lw=0.8,
                        ls="--", label=f"{column[:-2]}, numerical\nreference")
        ax.set_title(title)
        ax.set_ylabel(unit)
        mark_trip(ax, summary.get("trip_time_s"))
        time_axes(ax, time_scale)
        legend_beside(ax)
        ax.set_xlim(t[0], t[-1])
    text_panel(axes[-1], lines)
    return fig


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
    flat = {}
    for key, value in summary.items():
        if key in ("scenario", "metrics"):
            continue
        if key in ("timing", "software_limits_m") and isinstance(value, dict):
            flat.update({f"{key}.{k}": v for k, v in value.items()})
        else:
            flat[key] = value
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
