"""Run a scenario: validate, build, run, write summary.json, the time series and report.png.

Everything that can be checked is checked before the run folder exists, so bad input leaves
nothing behind. A fault during the run still closes the time series and writes a summary that
says what happened.
"""
from __future__ import annotations

import dataclasses
import time
from pathlib import Path

from .errors import ConfigError, RthmtError
from .experiments.dry import RUNNERS
from .experiments.harness import Bench
from .record.run_dir import RunDir, new_run_dir
from .record.summary import build_summary
from .record.timeseries import read_timeseries
from .rig.rig import SpringRangeError
from .scenario import DRY_KINDS, Scenario, load_scenario


def _preflight(scenario: Scenario, source: str, watch=()) -> None:
    """Build the rig once and check its start state (springs inside their linear range);
    read the FEM deck of a hybrid run; find the PLC symbols to watch."""
    if watch:
        if scenario.kind != "rthmt":
            raise RthmtError(f"--watch: a {scenario.kind} run has no ST PLC to watch "
                             "(kind = \"rthmt\" has)")
        from .loop.plc_setup import rig_plc
        from .record.watch import watch_channels

        watch_channels(rig_plc(scenario.cycle_s), list(watch))
    if scenario.kind not in DRY_KINDS:
        from .fem.deck import DeckError, read_deck
        from .loop.hybrid import deck_path

        try:
            read_deck(deck_path(scenario))
        except DeckError as exc:
            raise ConfigError(str(exc), source, "fem.deck") from None
        ratio = scenario.link.step_s / scenario.cycle_s
        if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
            raise ConfigError("must be a whole number of PLC cycles", source, "link.step_s")
        if scenario.link.substeps < 1:
            raise ConfigError("must be >= 1", source, "link.substeps")
    bench = Bench(scenario, None)
    hydro = bench.rig.model.hydro
    if hydro is not None:
        # the hydrostatics need the columns to pierce the surface
        mb, rho = hydro.members, hydro.rho
        low = rho * float(mb.volume_m3[~mb.is_column].sum())
        high = rho * float(mb.volume_m3.sum())
        mass = scenario.rig.carriage_mass_kg
        if not low < mass < high:
            raise ConfigError(f"a {mass} kg hull {'sinks' if mass >= high else 'floats on its pontoons'}"
                              f": it floats on its columns between {low:.0f} and {high:.0f} kg",
                              source, "rig.carriage_mass_kg")
    try:
        bench.rig.check_springs_at_start()
        if scenario.kind == "decay":
            c = scenario.rig
            for length in bench.rig.model.spring_lengths_m():
                for sign in (1, -1):
                    stretched = length + sign * scenario.decay.release_offset_m
                    if not c.spring_linear_min_m <= stretched <= c.spring_linear_max_m:
                        raise SpringRangeError(
                            f"a release from {scenario.decay.release_offset_m} m puts a spring at "
                            f"{stretched:.3f} m, outside its linear range "
                            f"{c.spring_linear_min_m}-{c.spring_linear_max_m} m")
    except SpringRangeError as exc:
        raise ConfigError(str(exc), source, "rig") from None


@dataclasses.dataclass(frozen=True)
class Viewer:
    """Where a run's Rerun recording goes: recording.rrd in the run folder, a spawned
    viewer, a running viewer at an address."""
    save: bool = False
    spawn: bool = False
    connect: str | None = None

    @property
    def wanted(self) -> bool:
        return self.save or self.spawn or bool(self.connect)


def _progress_printer():
    """Simulated time, real-time factor and time left on a terminal; silent otherwise."""
    import os
    import sys

    if not sys.stderr.isatty() or os.environ.get("CI"):
        return None
    start = time.perf_counter()

    def show(sim_s: float, total_s: float) -> None:
        wall = time.perf_counter() - start
        rtf = sim_s / wall if wall > 0 else 0.0
        left = (total_s - sim_s) / rtf if rtf > 0 else float("nan")
        print(f"\r  t = {sim_s:6.1f} / {total_s:.0f} s, {rtf:5.1f}x real time, "
              f"{left:5.0f} s left", end="", file=sys.stderr, flush=True)
    return show


def run_scenario(scenario: Scenario, out_dir: Path | None = None, runs_root: Path = Path("runs"),
                 source: str = "<scenario>", report: bool = True,
                 viewer: Viewer = Viewer(), ads=None, quiet: bool = False,
                 watch: list[str] = ()) -> tuple[Path, dict]:
    """``quiet``: no progress line (a campaign shows its own); ``watch``: PLC symbols to
    record every cycle (kind rthmt)."""
    _preflight(scenario, source, watch)
    path = Path(out_dir) if out_dir else new_run_dir(runs_root, scenario.name or scenario.kind)
    if path.exists() and any(path.iterdir()):
        raise ConfigError(f"output folder {path} exists and is not empty", source, "--out")
    run = RunDir(path)
    scenario_dict = dataclasses.asdict(scenario)
    state = {"outcome": "failed", "metrics": {}, "extra": {}}
    if watch:
        state["extra"]["watched_plc_symbols"] = list(watch)  # columns of the time series
    wall = time.perf_counter()

    def write_summary(simulated_s):
        summary = build_summary(scenario_dict, source, state["outcome"], state["metrics"],
                                wall_time_s=time.perf_counter() - wall,
                                simulated_time_s=simulated_s, extra=state["extra"])
        run.write_json("summary.json", summary)
        return summary

    logger = None
    if viewer.wanted:
        from .record.rerun_log import RerunLogger

        if scenario.kind in DRY_KINDS:
            from .experiments.harness import CHANNELS as channels
        elif scenario.kind == "rthmt_2dof":
            from .loop.hybrid2d import CHANNELS_2DOF as channels
        else:
            from .loop.hybrid import CHANNELS as channels
        logger = RerunLogger(list(channels), scenario.name,
                             save_path=path / "recording.rrd" if viewer.save else None,
                             spawn=viewer.spawn, connect=viewer.connect, cycle_s=scenario.cycle_s)
    progress = None if quiet else _progress_printer()
    if scenario.kind in DRY_KINDS:
        bench = Bench(scenario, run.timeseries)
        bench.observer = logger
        try:
            state["metrics"] = RUNNERS[scenario.kind](bench, read_timeseries)
            state["outcome"] = "completed"
        except RthmtError as exc:
            state["extra"]["error"] = str(exc)
            raise
        finally:
            bench.close()
            state["extra"]["warnings"] = [w for w in (bench.rig.spring_out_of_range,) if w]
            state["extra"]["rows"] = bench.writer.rows_written
            if logger is not None:
                logger.close()
                state["extra"]["rerun_samples"] = logger.counts
            summary = write_summary(bench.rig.time_s)
    else:
        from .loop import runs

        from .loop.hybrid2d import run_rthmt_2dof

        runner = {"rthmt": runs.run_rthmt, "pullout": runs.run_pullout,
                  "stability_map": runs.run_stability_map,
                  "rthmt_2dof": run_rthmt_2dof}[scenario.kind]
        try:
            if scenario.kind == "rthmt":
                metrics = runner(scenario, run, observer=logger, progress=progress, ads=ads,
                                 watch=watch)
            elif scenario.kind == "rthmt_2dof":
                metrics = runner(scenario, run, observer=logger)
            else:
                metrics = runner(scenario, run)
            state["metrics"] = metrics
            state["outcome"] = metrics.get("outcome", "completed")
        except RthmtError as exc:
            state["extra"]["error"] = str(exc)
            raise
        finally:
            if logger is not None:
                logger.close()
                state["extra"]["rerun_samples"] = logger.counts
            summary = write_summary(state["metrics"].get("simulated_time_s"))
            if progress is not None:
                import sys

                print(file=sys.stderr)
    if report:
        from .record.report import make_html, make_report

        make_report(path)
        make_html(path)
    return path, summary


def run_file(path: str | Path, overrides=(), seed=None, out_dir=None, report=True,
             viewer: Viewer = Viewer(), watch=()):
    scenario = load_scenario(path, overrides, seed)
    source = str(path)
    return run_scenario(scenario, out_dir, source=source, report=report, viewer=viewer,
                        watch=watch)
