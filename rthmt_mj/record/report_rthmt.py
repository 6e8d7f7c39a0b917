"""report.png of an RTHMT run: surge against the reference, mooring force, drives with their
software limits, the link delay as a histogram, and what happened in words.

The words about a trip come from one place, ``trip_explanation``: the layout leaves it a text
block of its own.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.ticker import MultipleLocator

from ..scaling import Scales
from .figure import (LIMIT_COLOUR, TRIP_COLOUR, legend_beside, mark_trip, text_panel, time_axes,
                     wrap)

# one name per drive (as in trip causes): the left drive moors, the right one makes the waves
MOORING = "mooring drive (left)"
ENVIRONMENTAL = "environmental drive (right)"

SUMMARY_KEYS = ("J1_ms", "J2_pct", "J3_pct", "J4_pct", "J5_pct", "link_delay_ms",
                "link_hold_ms", "drive_lag_ms", "damping_ratio", "reference_damping_ratio",
                "drives_off_time_s", "end_stop_time_s", "fem_error")
CRITERIA_NOTE = ("J1 lag of the rings' force behind the desired (a fresh FEM along the "
                 "carriage's motion); J2/J3 std/peak force error, J4/J5 std/peak surge error "
                 "against the reference, in % (docs/reference/criteria.md)")


def trip_explanation(summary: dict, table) -> list[str]:
    """What the trip was and why, as lines of text, from the run's own time series
    (rthmt_mj/record/trip_analysis.py). Empty for a run that did not trip."""
    if summary.get("outcome") != "tripped" or summary.get("trip_time_s") is None:
        return []
    from .trip_analysis import classify_trip

    m = summary.get("metrics", {})
    found = m.get("trip_analysis") or classify_trip(
        {c: table.column(c).to_numpy() for c in table.column_names}, summary["trip_time_s"],
        summary.get("trip_cause"), summary["scenario"], m.get("fem_error"))
    return [f"Trip at {summary['trip_time_s']:.3f} s: {summary.get('trip_cause')}",
            "Why it tripped: " + found["text"]]


def _limits(ax, pair, label):
    if pair:
        for i, y in enumerate(pair):
            ax.axhline(y, color=LIMIT_COLOUR, ls=":", lw=1.2, label=label if i == 0 else None)


def rthmt_figure(run_dir: Path, summary: dict, table, plt):
    col = lambda name: table.column(name).to_numpy()  # noqa: E731
    t = col("t_s")
    sc = summary["scenario"]
    floater = summary.get("rig_package", {}).get("floater", "floater")
    scales = Scales(**sc["scale"]) if "scale" in sc else Scales()
    trip_s = summary.get("trip_time_s")
    limits = summary.get("software_limits_m", {})
    info = _info_lines(summary, floater)
    story = trip_explanation(summary, table)
    text = wrap(info + ([""] + story if story else []))
    # the PLC scope: symbols recorded with --watch, one panel each after the drives
    scope = [name for name in summary.get("watched_plc_symbols", [])
             if name in table.column_names]
    ratios = [3, 3, 3] + [2] * len(scope) + [2.4, 0.2 + 0.16 * len(text)]
    fig = plt.figure(figsize=(12, 17 + 2.4 * len(scope) + 0.14 * len(text)),
                     layout="constrained")
    grid = fig.add_gridspec(len(ratios), 1, height_ratios=ratios)
    panels = [fig.add_subplot(grid[i]) for i in range(len(ratios))]
    axes = panels[:3] + panels[3 + len(scope):]
    for ax, name in zip(panels[3:3 + len(scope)], scope):
        ax.plot(t, col(name).astype(float), lw=1, label=name)
        ax.set_title(f"PLC symbol {name} (rthmt run --watch)")
        ax.set_ylabel(name)
        mark_trip(ax, trip_s)
        time_axes(ax, Scales(**sc["scale"]).time if "scale" in sc else None)
        legend_beside(ax)
        ax.set_xlim(t[0], t[-1])

    ax = axes[0]
    ax.plot(t, col("surge_m"), lw=1, label=f"{floater} surge (encoder)")
    ref = run_dir / "reference.parquet"
    if ref.exists():
        import pyarrow.parquet as pq

        r = pq.read_table(ref)
        ax.plot(r.column("t_s").to_numpy(), r.column("surge_m").to_numpy(), lw=1, ls="--",
                label="numerical reference\n(ideal actuators, no\nfriction, no delay)")
    _limits(ax, limits.get("carriage_surge_m"), "surge limit (PLC)")
    ax.set_title("Surge")
    ax.set_ylabel("surge [m], model scale")

    ax = axes[1]
    ax.plot(t, col("force_command_n"), lw=1,
            label=f"FEM force / {scales.force:g}^3\n(command)")
    ax.plot(t, col("ring_mooring_n"), lw=1, label="spring force, force\nrings (mooring part)")
    ax.plot(t, col("force_achieved_n"), lw=0.8, alpha=0.7, label="spring force, true")
    ax.set_title(f"Mooring force on the {floater}: FEM against springs")
    ax.set_ylabel("force [N], model scale")

    ax = axes[2]
    # colour: which drive; dashed: set point, solid: actual
    ax.plot(t, col("target_left_m"), lw=1, ls="--", color="tab:blue",
            label=f"{MOORING}\nset point")
    ax.plot(t, col("drive_left_m"), lw=1, color="tab:blue", alpha=0.6,
            label=f"{MOORING}\nactual")
    ax.plot(t, col("target_right_m"), lw=1, ls="--", color="tab:green",
            label=f"{ENVIRONMENTAL}\nset point")
    ax.plot(t, col("drive_right_m"), lw=1, color="tab:green", alpha=0.6,
            label=f"{ENVIRONMENTAL}\nactual")
    _limits(ax, limits.get("mooring_drive_left_m"), f"software limit,\n{MOORING}")
    right = limits.get("environmental_drive_right_m")
    if right:
        for i, y in enumerate(right):
            ax.axhline(y, color=LIMIT_COLOUR, ls="-.", lw=1.0,
                       label=f"software limit,\n{ENVIRONMENTAL}" if i == 0 else None)
    ax.set_title("Drives: set point against actual position")
    ax.set_ylabel("position [m]")

    cause = summary.get("trip_cause") if summary["outcome"] == "tripped" else None
    for i, a in enumerate(axes[:3]):
        mark_trip(a, trip_s, cause=cause if i == 0 else None)
        time_axes(a, scales.time)
        legend_beside(a)
        a.set_xlim(t[0], t[-1])

    ax = axes[3]
    new = col("link_new").astype(bool)
    delays = col("link_delay_ms")[new]
    if len(delays):
        step_ms = 1e3 * sc["cycle_s"]
        # a bin per PLC cycle (forces arrive at the start of a cycle)
        lo, hi = (int(np.round(v / step_ms)) for v in (delays.min(), delays.max()))
        edges = (np.arange(lo, hi + 2) - 0.5) * step_ms
        ax.hist(delays, bins=edges, color="tab:blue", rwidth=0.85,
                label=f"{len(delays)} forces,\nmean {delays.mean():.2f} ms")
        ax.set_xlim(edges[0] - 0.5 * step_ms, edges[-1] + 0.5 * step_ms)
        ax.xaxis.set_major_locator(MultipleLocator(step_ms))
        legend_beside(ax)
    else:
        ax.text(0.5, 0.5, "no FEM force reached the PLC in this run", ha="center",
                va="center", transform=ax.transAxes)
    ax.set_title("Link: delay of each FEM force when it reached the PLC (PLC cycles)")
    ax.set_xlabel("delay [ms], model scale")
    ax.set_ylabel("forces")
    ax.grid(alpha=0.3)

    text_panel(axes[4], text)
    head = f"{sc.get('name') or sc['kind']}: {summary['outcome']}"
    if summary["outcome"] == "tripped":
        head += f" at {trip_s:.3f} s, {summary.get('trip_cause')}"
        fig.suptitle(head, color=TRIP_COLOUR, fontsize=11)
    else:
        fig.suptitle(head, fontsize=11)
    return fig


def _fmt(value) -> str:
    if isinstance(value, float):
        return f"{value:.4g}"
    if isinstance(value, dict):
        return ", ".join(f"{k} {_fmt(v)}" for k, v in value.items())
    return str(value)


def _info_lines(summary: dict, floater: str) -> list[str]:
    sc = summary["scenario"]
    m = summary["metrics"]
    lines = [f"{sc.get('name')} ({sc['kind']}), {sc['rig']['carriage_mass_kg']} kg {floater}, "
             f"outcome {summary['outcome']}"]
    pairs = [f"{k} = {_fmt(m[k])}" for k in SUMMARY_KEYS if m.get(k) is not None]
    for i in range(0, len(pairs), 3):
        lines.append(";  ".join(pairs[i:i + 3]))
    timing = summary.get("timing", {})
    if timing.get("real_time_factor_loop"):
        lines.append(f"loop speed: {timing['real_time_factor_loop']:.3g}x real time "
                     "(rig, PLC, link and FEM)")
    lines.append(CRITERIA_NOTE)
    return lines
