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


def _finished_summary(path: Path) -> dict | None:
    try:
        summary = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    return summary if summary.get("outcome") not in (None, "failed", "interrupted") else None


def run_one(scenario: str, spec: RunSpec, run_dir: str, metrics: list[str]) -> dict:
    """One campaign run in its own folder; never raises (a failure is a row, its outcome
    "failed"; an interrupt is a row with status "interrupted")."""
    row = {"run_id": spec.run_id, "seed": spec.seed, **{f"param:{k}": v for k, v in spec.params.items()}}
    summary_path = Path(run_dir) / "summary.json"
    summary = None
    if summary_path.exists():
        try:
            summary = json.loads(summary_path.read_text())
        except (OSError, ValueError):
            summary = None
        # a run that failed or was interrupted is run again on resume
        if summary is not None and summary.get("outcome") not in ("failed", "interrupted"):
            row.update(status="done", error=None, reused=True)
            if not (Path(run_dir) / "report.png").exists():  # interrupted while reporting
                from ..record.report import make_report

                make_report(Path(run_dir))
        else:
            summary = None
    if summary is None:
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
        except KeyboardInterrupt:
            summary = _finished_summary(summary_path)
            if summary is None:
                row.update(status="interrupted", error="interrupted", reused=False,
                           **{f"metric:{key}": None for key in metrics})
                return row
            # the run itself had finished (its summary.json written) when the interrupt came
            # during its report: a result (a resume makes the report), and the campaign stops
            row.update(status="done", error=None, reused=False, _interrupted=True)
        except Exception as exc:  # noqa: BLE001 - recorded, the campaign goes on
            row.update(status="failed", error=" ".join(f"{type(exc).__name__}: {exc}".split()),
                       reused=False)
            for key in metrics:
                row[f"metric:{key}"] = "failed" if key == "outcome" else None
            return row
    row["outcome"] = summary.get("outcome")  # every run's, for the heat map and the table
    row["trip_time_s"] = summary.get("trip_time_s")
    for key in metrics:
        value = _metric(summary, key)
        row[f"metric:{key}"] = value if not isinstance(value, (dict, list)) else json.dumps(value)
    return row


def _ignore_sigint() -> None:
    """Pool workers leave SIGINT to the campaign: it cancels what has not started, and each
    started run finishes (a terminal's Ctrl-C reaches the workers' group: see run_campaign)."""
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)


class _Sigint:
    """Ctrl-C seen even where Python swallows its KeyboardInterrupt: one raised while a weakref
    callback or a __del__ runs (a figure freed during a report) is printed as "Exception
    ignored" and lost. The flag stops the campaign after the run in hand."""

    def __enter__(self):
        import signal

        self.seen, self.old = False, None
        try:
            self.old = signal.signal(signal.SIGINT, self._handler)
        except ValueError:  # not the main thread: the caller's handling stands
            pass
        return self

    def _handler(self, signum, frame):
        self.seen = True
        raise KeyboardInterrupt

    def __exit__(self, *exc):
        import signal

        if self.old is not None:
            signal.signal(signal.SIGINT, self.old)
        return False


def run_campaign(campaign: Campaign, out_dir: Path, workers: int = 1,
                 scheduler: str | None = None, progress=None) -> tuple[Path, list[dict], bool]:
    """(table path, rows of the finished runs, interrupted). SIGINT stops the campaign:
    runs not started are left out, finished ones are in the table, and rerunning the same
    campaign resumes it."""
    out_dir = Path(out_dir)
    runs_dir = out_dir / "runs"
    runs_dir.mkdir(parents=True, exist_ok=True)
    jobs = [(str(campaign.scenario), spec, str(runs_dir / spec.run_id), campaign.metrics)
            for spec in campaign.runs]
    rows = []
    interrupted = False
    t0 = time.perf_counter()

    def done(row):
        nonlocal interrupted
        if row["status"] == "interrupted":
            interrupted = True
            return
        if row.pop("_interrupted", False):
            interrupted = True
        rows.append(row)
        if progress:
            progress(len(rows), len(jobs), time.perf_counter() - t0)

    sigint = _Sigint()
    try:
        with sigint:
            _run_jobs(jobs, scheduler, workers, done, sigint, lambda: interrupted)
    except KeyboardInterrupt:
        interrupted = True
    interrupted = interrupted or sigint.seen
    order = {spec.run_id: i for i, spec in enumerate(campaign.runs)}
    rows.sort(key=lambda r: order[r["run_id"]])
    if not rows:
        return out_dir / "campaign.parquet", rows, interrupted
    table_path = write_table(rows, out_dir / "campaign.parquet")
    from .plots import campaign_plots

    campaign_plots(campaign, rows, out_dir)
    return table_path, rows, interrupted


def _run_jobs(jobs, scheduler, workers, done, sigint, interrupted) -> None:
    """Run ``jobs``, each finished row to ``done``; stop at Ctrl-C (``sigint.seen``, or
    ``interrupted()``: a run that came back interrupted)."""
    if scheduler:
        from distributed import Client

        with Client(scheduler) as client:
            futures = [client.submit(run_one, *job, pure=False) for job in jobs]
            try:
                for future in futures:
                    done(future.result())
                    if sigint.seen:
                        raise KeyboardInterrupt
            except KeyboardInterrupt:
                client.cancel(futures)
                raise
    elif workers <= 1:
        for job in jobs:
            done(run_one(*job))
            if interrupted() or sigint.seen:
                break
    else:
        with ProcessPoolExecutor(max_workers=workers, initializer=_ignore_sigint) as pool:
            futures = [pool.submit(run_one, *job) for job in jobs]
            try:
                for future in as_completed(futures):
                    done(future.result())
                    if sigint.seen:
                        raise KeyboardInterrupt
            except KeyboardInterrupt:
                for future in futures:
                    future.cancel()
                for future in futures:  # the started runs finish and are kept
                    if not future.cancelled():
                        done(future.result())
                raise


def unknown_metrics(campaign: Campaign, out_dir: Path, rows: list[dict]) -> tuple[list, list]:
    """(metrics in no finished run's summary.json, the names it has): a metric's name can only
    be known once a run of the scenario's kind has finished."""
    for row in rows:
        if row["status"] != "done":
            continue
        path = Path(out_dir) / "runs" / row["run_id"] / "summary.json"
        try:
            summary = json.loads(path.read_text())
        except (OSError, ValueError):
            continue
        known = sorted(set(summary) | set(summary.get("metrics", {})))
        return [m for m in campaign.metrics if m not in known], known
    return [], []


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
