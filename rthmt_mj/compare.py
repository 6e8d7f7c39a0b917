"""Comparisons: the same criteria for runs of different scenarios, as one table and one plot.

    name = "dry_vs_water"
    description = "..."
    metrics = ["J4_pct", "J5_pct", "J2_pct", "outcome"]
    [[case]]
    label = "dry rig, 15 kg"
    scenario = "../rthmt_regular.toml"     # relative to this file
    overrides = ["rthmt.friction_compensation=true"]

``rthmt compare FILE [--out DIR] [--workers N]`` runs each case into DIR/<n>-<label>/ (as
``rthmt run`` does, reusing a case whose summary.json is there) and writes comparison.json,
comparison.md and comparison.png.

An optional table adds each case's critical carriage mass, by bisection as the stability map
finds it (rthmt_mj.procedures.rthmt.bisect_critical_mass; probes of the case's own scenario and
overrides; stable = completes without a trip), at each latency, as the metrics
``critical_mass_<latency in ms>ms_kg`` (cached in the case folder's critical_mass.json):

    [critical_mass]
    latencies_s = [0.002, 0.016]
    mass_min_kg = 0.25
    mass_max_kg = 16.0
    tolerance_kg = 0.25
    duration_s = 10.0
"""
from __future__ import annotations

import json
import re
from dataclasses import dataclass
from pathlib import Path

from .config import check_keys, load_toml
from .errors import ConfigError, RunFailed
from .scenario import load_scenario

KEYS = {"name", "description", "metrics", "case", "critical_mass"}
CASE_KEYS = {"label", "scenario", "overrides"}
CRITICAL_KEYS = {"latencies_s", "mass_min_kg", "mass_max_kg", "tolerance_kg", "duration_s"}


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


@dataclass(frozen=True)
class CriticalMassSpec:
    latencies_s: tuple
    mass_min_kg: float
    mass_max_kg: float
    tolerance_kg: float
    duration_s: float

    def metric(self, latency_s: float) -> str:
        return f"critical_mass_{latency_s * 1e3:g}ms_kg"


def load_critical_mass_spec(path: str | Path) -> CriticalMassSpec | None:
    """The comparison's [critical_mass] table, checked; None without one."""
    path = Path(path)
    table = load_toml(path, "comparison file").get("critical_mass")
    if table is None:
        return None
    src = str(path)
    if not isinstance(table, dict):
        raise ConfigError("must be a table", src, "critical_mass")
    check_keys(table, CRITICAL_KEYS, src, "critical_mass.")
    lat = table.get("latencies_s")
    if (not isinstance(lat, list) or not lat
            or not all(isinstance(v, (int, float)) and 0 <= v <= 1.0 for v in lat)):
        raise ConfigError("a list of latencies 0-1 s", src, "critical_mass.latencies_s")
    values = {}
    for key, default in (("mass_min_kg", 0.25), ("mass_max_kg", 40.0), ("tolerance_kg", 0.25),
                         ("duration_s", 10.0)):
        v = table.get(key, default)
        if not isinstance(v, (int, float)) or isinstance(v, bool) or not 0 < v <= 1e4:
            raise ConfigError(f"must be a number > 0, got {v!r}", src, f"critical_mass.{key}")
        values[key] = float(v)
    if values["mass_min_kg"] >= values["mass_max_kg"]:
        raise ConfigError("must be below mass_max_kg", src, "critical_mass.mass_min_kg")
    return CriticalMassSpec(tuple(float(v) for v in lat), **values)


def case_critical_masses(case: Case, spec: CriticalMassSpec, folder: Path) -> dict:
    """The case's critical mass at each latency (bisection), cached in critical_mass.json."""
    from .procedures.rthmt import bisect_critical_mass, probe_stable

    path = folder / "critical_mass.json"
    if path.exists():
        return json.loads(path.read_text())
    s = load_scenario(case.scenario, case.overrides)
    out = {"spec": spec.__dict__ | {"latencies_s": list(spec.latencies_s)}, "latencies": []}
    for latency in spec.latencies_s:
        res, probes = bisect_critical_mass(
            lambda mass, latency=latency: probe_stable(s, mass, latency, spec.duration_s),
            spec.mass_min_kg, spec.mass_max_kg, spec.tolerance_kg)
        out["latencies"].append({"latency_s": latency, **res, "probes": probes})
        out[spec.metric(latency)] = res["critical_mass_kg"]
    folder.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(out, indent=2))
    return out


def _run_case(case: Case, folder: Path, spec: CriticalMassSpec | None) -> None:
    """One case's run (reused when its summary.json is there) and critical masses."""
    from .run import run_scenario

    if not (folder / "summary.json").exists():
        scenario = load_scenario(case.scenario, case.overrides)
        try:
            run_scenario(scenario, out_dir=folder, source=str(case.scenario), report=False,
                         quiet=True)
        except RunFailed:  # recorded (outcome failed, the error); the comparison goes on
            pass
    if spec is not None:
        case_critical_masses(case, spec, folder)


def _slug(text: str) -> str:
    return re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-")[:40]


def run_comparison(path: str | Path, out: Path, workers: int = 1) -> list[dict]:
    """``workers`` > 1: the cases run in a process pool (each case's run and bisection in
    one process)."""
    from .progress import Progress
    from .run import run_scenario

    name, description, metrics, cases = load_comparison(path)
    spec = load_critical_mass_spec(path)
    if spec is not None:
        metrics = list(metrics) + [spec.metric(v) for v in spec.latencies_s
                                   if spec.metric(v) not in metrics]
    out.mkdir(parents=True, exist_ok=True)
    folders = [out / f"{i}-{_slug(c.label)}" for i, c in enumerate(cases, 1)]
    if workers > 1:
        from concurrent.futures import ProcessPoolExecutor

        with ProcessPoolExecutor(workers) as pool:
            for future in [pool.submit(_run_case, c, f, spec) for c, f in zip(cases, folders)]:
                future.result()
    rows = []
    # one line per case (each run prints its own progress line below it)
    bar = Progress("compare", len(cases))
    for i, (case, folder) in enumerate(zip(cases, folders), 1):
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
        m = dict(summary.get("metrics", summary))
        if spec is not None:
            m.update({k: v for k, v in case_critical_masses(case, spec, folder).items()
                      if k.startswith("critical_mass_")})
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
