"""report.png of a run folder, made from the stored time series and summary.json."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np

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
    }.get(kind, [surge, rings, drives])


def make_report(run_dir: str | Path) -> Path:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    run_dir = Path(run_dir)
    summary = json.loads((run_dir / "summary.json").read_text())
    table = read_timeseries(run_dir)
    t = table.column("t_s").to_numpy()
    kind = summary["scenario"]["kind"]
    panels = _panels(kind)
    fig, axes = plt.subplots(len(panels) + 1, 1, figsize=(11, 3.0 * (len(panels) + 1)),
                             gridspec_kw={"height_ratios": [3] * len(panels) + [1.6]})
    for ax, (title, columns, unit) in zip(axes, panels):
        for column, label in columns:
            ax.plot(t, table.column(column).to_numpy(), label=label, lw=1)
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
            value = "[" + ", ".join(f"{v:.4f}" for v in value[:8]) + (" ..." if len(value) > 8 else "") + "]"
        elif isinstance(value, float):
            value = f"{value:.4g}"
        lines.append(f"{key} = {value}")
    for warning in summary.get("warnings", []):
        lines.append(f"warning: {warning}")
    ax.text(0.0, 1.0, "\n".join(lines), va="top", family="monospace", fontsize=9)
    fig.tight_layout()
    out = run_dir / "report.png"
    tmp = run_dir / "report.tmp.png"
    fig.savefig(tmp, dpi=90)
    plt.close(fig)
    tmp.replace(out)
    return out
