"""Comparisons: the same criteria for runs of different scenarios, as one table and one plot.

    name = "dry_vs_water"
    description = "..."
    metrics = ["J4_pct", "J5_pct", "J2_pct", "outcome"]
    [[case]]
    label = "dry rig, 15 kg"
    scenario = "../rthmt_regular.toml"     # relative to this file
    overrides = ["rthmt.friction_compensation=true"]

``rthmt compare FILE [--out DIR]`` runs each case into DIR/<n>-<label>/ (as ``rthmt run``
does, reusing a case whose summary.json is there) and writes comparison.json, comparison.md
and comparison.png.
"""
from __future__ import annotations

import json
import re
from dataclasses import dataclass
from pathlib import Path

from .config import check_keys, load_toml
from .errors import ConfigError, RunFailed
from .scenario import load_scenario

KEYS = {"name", "description", "metrics", "case"}
CASE_KEYS = {"label", "scenario", "overrides"}


@dataclass
class Case:
    label: str
    scenario: Path
    overrides: list[str]


def load_comparison(path: str | Path):
    path = Path(path)
    table = load_toml(path, "comparison file")
    src = str(path)
    check_keys(table, KEYS, src)
    cases = []
    raw = table.get("case")
    if not isinstance(raw, list) or not raw:
        raise ConfigError("needs at least one [[case]]", src, "case")
    for i, c in enumerate(raw):
        where = f"case[{i}]"
        check_keys(c, CASE_KEYS, src, f"{where}.")
        for key in ("label", "scenario"):
            if not isinstance(c.get(key), str):
                raise ConfigError("missing (a string)", src, f"{where}.{key}")
        overrides = c.get("overrides", [])
        if not isinstance(overrides, list) or not all(isinstance(o, str) for o in overrides):
            raise ConfigError("must be a list of KEY=VALUE strings", src, f"{where}.overrides")
        scenario = (path.parent / c["scenario"]).resolve()
        # every case validated before anything runs
        try:
            load_scenario(scenario, overrides)
        except ConfigError as exc:
            raise ConfigError(f"{exc}", src, f"{where}") from None
        cases.append(Case(c["label"], scenario, overrides))
    metrics = table.get("metrics", ["J4_pct", "J5_pct", "outcome"])
    return table.get("name", path.stem), table.get("description", ""), metrics, cases


def _slug(text: str) -> str:
    return re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-")[:40]


def run_comparison(path: str | Path, out: Path) -> list[dict]:
    from .progress import Progress
    from .run import run_scenario

    name, description, metrics, cases = load_comparison(path)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    # one line per case (each run prints its own progress line below it)
    bar = Progress("compare", len(cases))
    for i, case in enumerate(cases, 1):
        folder = out / f"{i}-{_slug(case.label)}"
        summary_path = folder / "summary.json"
        if summary_path.exists():
            summary = json.loads(summary_path.read_text())
            bar.advance(reused=True)
        else:
            bar.stage(f"running case {i}: {case.label}")
            bar.close()
            scenario = load_scenario(case.scenario, case.overrides)
            try:
                run_scenario(scenario, out_dir=folder, source=str(case.scenario), report=False)
            except RunFailed:  # recorded (outcome failed, the error); the comparison goes on
                pass
            summary = json.loads(summary_path.read_text())
            bar.advance()
        m = summary.get("metrics", summary)
        rows.append({"label": case.label, "folder": folder.name,
                     **{k: m.get(k, summary.get(k)) for k in metrics}})
    bar.stage("plotting")
    bar.close()
    (out / "comparison.json").write_text(json.dumps({"name": name, "description": description,
                                                     "rows": rows}, indent=2))
    (out / "comparison.md").write_text(markdown_table(rows, metrics))
    comparison_plot(out, rows)
    return rows


def markdown_table(rows: list[dict], metrics: list[str]) -> str:
    def fmt(v):
        return f"{v:.3f}" if isinstance(v, float) else ("-" if v is None else str(v))

    lines = ["| case | " + " | ".join(metrics) + " |",
             "|---|" + "---|" * len(metrics)]
    lines += ["| " + r["label"] + " | " + " | ".join(fmt(r[k]) for k in metrics) + " |"
              for r in rows]
    return "\n".join(lines) + "\n"


def comparison_plot(out: Path, rows: list[dict]) -> Path:
    """J4 and J5 per case, and each case's surge against its numerical reference."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np
    import pyarrow.parquet as pq

    from .record.timeseries import read_timeseries

    fig = plt.figure(figsize=(11, 3 + 2.0 * len(rows)))
    grid = fig.add_gridspec(1 + len(rows), 1, height_ratios=[1.6] + [1.0] * len(rows))
    ax = fig.add_subplot(grid[0])
    x = np.arange(len(rows))
    for j, (key, colour) in enumerate((("J4_pct", "tab:blue"), ("J5_pct", "tab:orange"))):
        vals = [r.get(key) if isinstance(r.get(key), (int, float)) else np.nan for r in rows]
        ax.bar(x + (j - 0.5) * 0.38, vals, 0.38, label=key, color=colour)
    ax.set_xticks(x, [r["label"] for r in rows], fontsize=8)
    ax.set_ylabel("error, % of the reference")
    ax.set_title("Response against the numerical reference: J4 (std), J5 (peak)")
    ax.legend()
    for i, r in enumerate(rows):
        a = fig.add_subplot(grid[1 + i])
        folder = out / r["folder"]
        table = read_timeseries(folder)
        # the floater's true surge (what J4/J5 compare), else the sensor's (older runs)
        col = "surge_true_m" if "surge_true_m" in table.column_names else "surge_m"
        t, surge = table.column("t_s").to_numpy(), table.column(col).to_numpy()
        a.plot(t, surge, lw=0.8, label="twin: true surge" if col == "surge_true_m"
               else "twin: surge (sensor)")
        ref_path = folder / "reference.parquet"
        if ref_path.exists():
            ref = pq.read_table(ref_path)
            a.plot(ref.column("t_s").to_numpy(), ref.column("surge_m").to_numpy(), lw=0.8,
                   ls="--", label="numerical reference")
        a.set_ylabel("surge [m]")
        a.set_title(r["label"], fontsize=9)
        a.legend(fontsize=7, loc="upper right")
    a.set_xlabel("time [s], model scale")
    fig.tight_layout()
    path = out / "comparison.png"
    fig.savefig(path, dpi=90)
    plt.close(fig)
    return path
