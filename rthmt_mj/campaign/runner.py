"""Run a campaign: one run folder per run (as `rthmt run` makes), a Parquet table of parameters
and metrics, plots. Locally on a process pool; with a scheduler address on a Dask cluster.
Finished runs (a summary.json in their folder) are not run again; a failing run is recorded
with its error and the campaign goes on."""
from __future__ import annotations

import json
import os
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from pathlib import Path

import pyarrow as pa
import pyarrow.parquet as pq

from .spec import Campaign, RunSpec


def _metric(summary: dict, key: str):
    if key in summary:
        return summary[key]
    return summary.get("metrics", {}).get(key)


def run_one(scenario: str, spec: RunSpec, run_dir: str, metrics: list[str]) -> dict:
    """One campaign run in its own folder; never raises (a failure is a row)."""
    row = {"run_id": spec.run_id, "seed": spec.seed, **{f"param:{k}": v for k, v in spec.params.items()}}
    summary_path = Path(run_dir) / "summary.json"
    if summary_path.exists():
        summary = json.loads(summary_path.read_text())
        row.update(status="done", error=None, reused=True)
    else:
        try:
            from ..run import run_scenario
            from ..scenario import load_scenario

            s = load_scenario(scenario, spec.overrides, spec.seed)
            if Path(run_dir).exists():  # a run killed half-way: start it again
                import shutil

                shutil.rmtree(run_dir)
            _, summary = run_scenario(s, Path(run_dir), source=scenario, report=True,
                                      quiet=True)
            row.update(status="done", error=None, reused=False)
        except Exception as exc:  # noqa: BLE001 - recorded, the campaign goes on
            row.update(status="failed", error=f"{type(exc).__name__}: {exc}", reused=False)
            for key in metrics:
                row[f"metric:{key}"] = None
            return row
    row["outcome"] = summary.get("outcome")  # every run's, for the heat map and the table
    row["trip_time_s"] = summary.get("trip_time_s")
    for key in metrics:
        value = _metric(summary, key)
        row[f"metric:{key}"] = value if not isinstance(value, (dict, list)) else json.dumps(value)
    return row


def run_campaign(campaign: Campaign, out_dir: Path, workers: int = 1,
                 scheduler: str | None = None, progress=None) -> tuple[Path, list[dict]]:
    out_dir = Path(out_dir)
    runs_dir = out_dir / "runs"
    runs_dir.mkdir(parents=True, exist_ok=True)
    jobs = [(str(campaign.scenario), spec, str(runs_dir / spec.run_id), campaign.metrics)
            for spec in campaign.runs]
    rows = []
    t0 = time.perf_counter()
    if scheduler:
        from distributed import Client

        with Client(scheduler) as client:
            futures = [client.submit(run_one, *job, pure=False) for job in jobs]
            for future in futures:
                rows.append(future.result())
                if progress:
                    progress(len(rows), len(jobs), time.perf_counter() - t0)
    elif workers <= 1:
        for job in jobs:
            rows.append(run_one(*job))
            if progress:
                progress(len(rows), len(jobs), time.perf_counter() - t0)
    else:
        with ProcessPoolExecutor(max_workers=workers) as pool:
            futures = [pool.submit(run_one, *job) for job in jobs]
            for future in as_completed(futures):
                rows.append(future.result())
                if progress:
                    progress(len(rows), len(jobs), time.perf_counter() - t0)
    order = {spec.run_id: i for i, spec in enumerate(campaign.runs)}
    rows.sort(key=lambda r: order[r["run_id"]])
    table_path = write_table(rows, out_dir / "campaign.parquet")
    from .plots import campaign_plots

    campaign_plots(campaign, rows, out_dir)
    return table_path, rows


def write_table(rows: list[dict], path: Path) -> Path:
    columns = sorted({k for row in rows for k in row}, key=lambda k: (not k == "run_id", k))
    data = {}
    for col in columns:
        values = [row.get(col) for row in rows]
        if all(v is None or isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
            data[col] = pa.array([None if v is None else float(v) for v in values], pa.float64())
        else:
            data[col] = pa.array([None if v is None else str(v) for v in values], pa.string())
    tmp = path.with_suffix(".parquet.tmp")
    pq.write_table(pa.table(data), tmp)
    os.replace(tmp, path)
    return path
