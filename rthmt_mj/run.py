"""Run a scenario: validate, build, run, write summary.json, the time series and report.png.

Everything that can be checked is checked before the run folder exists, so bad input leaves
nothing behind. A fault during the run still closes the time series and writes a summary that
says what happened.
"""
from __future__ import annotations

import dataclasses
import shutil
import time
from pathlib import Path

from .errors import ConfigError, RthmtError
from .experiments.dry import RUNNERS
from .experiments.harness import Bench
from .record.run_dir import RunDir, new_run_dir
from .record.timeseries import read_timeseries
from .rig.rig import SpringRangeError
from .scenario import Scenario, load_scenario


def _preflight(scenario: Scenario, source: str) -> None:
    """Build the rig once and check its start state (springs inside their linear range)."""
    bench = Bench(scenario, None)
    try:
        bench.rig.check_springs_at_start()
        if scenario.kind == "decay":
            c = scenario.rig
            for length in bench.rig.model.spring_lengths_m():
                for sign in (1, -1):
                    l = length + sign * scenario.decay.release_offset_m
                    if not c.spring_linear_min_m <= l <= c.spring_linear_max_m:
                        raise SpringRangeError(
                            f"a release from {scenario.decay.release_offset_m} m puts a spring at "
                            f"{l:.3f} m, outside its linear range "
                            f"{c.spring_linear_min_m}-{c.spring_linear_max_m} m")
    except SpringRangeError as exc:
        raise ConfigError(str(exc), source, "rig") from None


def run_scenario(scenario: Scenario, out_dir: Path | None = None, runs_root: Path = Path("runs"),
                 source: str = "<scenario>", report: bool = True) -> tuple[Path, dict]:
    _preflight(scenario, source)
    path = Path(out_dir) if out_dir else new_run_dir(runs_root, scenario.name or scenario.kind)
    if path.exists() and any(path.iterdir()):
        raise ConfigError(f"output folder {path} exists and is not empty", source, "--out")
    run = RunDir(path)
    bench = Bench(scenario, run.timeseries)
    summary = {"scenario": dataclasses.asdict(scenario), "source": source,
               "outcome": "failed", "metrics": {}}
    wall = time.perf_counter()
    try:
        metrics = RUNNERS[scenario.kind](bench, read_timeseries)
        summary["outcome"] = "completed"
        summary["metrics"] = metrics
    except RthmtError as exc:
        summary["error"] = str(exc)
        raise
    finally:
        bench.close()
        elapsed = time.perf_counter() - wall
        summary["wall_time_s"] = elapsed
        summary["simulated_time_s"] = bench.rig.time_s
        summary["real_time_factor"] = bench.rig.time_s / elapsed if elapsed > 0 else None
        summary["warnings"] = [w for w in (bench.rig.spring_out_of_range,) if w]
        summary["rows"] = bench.writer.rows_written
        run.write_json("summary.json", summary)
    if report:
        from .record.report import make_report

        make_report(path)
    return path, summary


def run_file(path: str | Path, overrides=(), seed=None, out_dir=None, report=True):
    scenario = load_scenario(path, overrides, seed)
    source = str(path)
    return run_scenario(scenario, out_dir, source=source, report=report)
