"""Run a scenario: validate, build, run, write summary.json, the time series and report.png.

Everything that can be checked is checked before the run folder exists, so bad input leaves
nothing behind. A fault during the run still closes the time series and writes a summary that
says what happened.
"""
from __future__ import annotations

import dataclasses
import time
from pathlib import Path

from . import guard
from .errors import ConfigError, RthmtError, RunFailed
from .procedures import PROCEDURES, sections_by_kind
from .procedures.dry_bench import DryBench
from .record.run_dir import RunDir, new_run_dir
from .record.summary import build_summary
from .record.timeseries import read_timeseries
from .rig.rig import SpringRangeError
from .scenario import DRY_KINDS, Scenario, load_scenario


def _preflight(scenario: Scenario, source: str, watch=()) -> None:
    """Build the rig once and check its start state (springs inside their linear range);
    read the FEM deck of a hybrid run; find the PLC symbols to watch."""
    # the rig package as `rthmt rig check` checks it (its model, PLC, I/O map, link and
    # start-up symbols): a broken package is refused here with its file and key, before a
    # run folder exists
    from .rig_check import check_package

    problems = check_package(scenario.rig.package, scenario, run=False) \
        if scenario.rig.package else []
    if problems:
        raise ConfigError("; ".join(problems[:3]) + (f" (and {len(problems) - 3} more: rthmt "
                                                     "rig check)" if len(problems) > 3 else ""),
                          None, None)
    if watch:
        if scenario.kind not in ("rthmt", "rthmt_2dof"):
            raise RthmtError(f"--watch: a {scenario.kind} run has no ST PLC to watch "
                             "(kinds rthmt and rthmt_2dof have)")
        from .loop.plc_setup import package_plc
        from .plc.watch import watch_channels
        from .rig.package import package_of

        watch_channels(package_plc(package_of(scenario.rig), scenario.cycle_s,
                                   scenario.rthmt.plc_sources), list(watch))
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
        from .loop.plc_constants import check_rig_constants

        check_rig_constants(scenario, source)
    from .rig.package import package_of

    concept = package_of(scenario.rig).actuation
    if concept != "springs":
        # an actuation package (issue 18): its rig class checks its own start (pretension,
        # load link); the dry tests drive the thesis' position drives
        if scenario.kind in DRY_KINDS:
            raise ConfigError(f"a {scenario.kind} test drives the thesis' position drives; the "
                              f"{concept} package runs rthmt, pullout, stability_map, "
                              "load_tracking and disturbance_rejection", source, "rig.package")
        return
    bench = DryBench(scenario, None)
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
            # the release scatters (decay.release_scatter_m, 1 sigma): 2 sigma (95 % of the
            # seeds' draws) must stay in the linear range; a rarer draw beyond it fails that
            # run with the spring range in its one error line (the shipped decay has 2.4
            # sigma left)
            reach = scenario.decay.release_offset_m + 2 * scenario.decay.release_scatter_m
            for length in bench.rig.model.spring_lengths_m():
                for sign in (1, -1):
                    stretched = length + sign * reach
                    if not c.spring_linear_min_m <= stretched <= c.spring_linear_max_m:
                        raise SpringRangeError(
                            f"a release from {scenario.decay.release_offset_m} m "
                            f"(+ 2 x {scenario.decay.release_scatter_m} m scatter) puts a spring at "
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
                 watch: list[str] = (), qtm=None) -> tuple[Path, dict]:
    """Run ``scenario`` into a new run folder. Bad input (ConfigError) leaves no folder; a
    fault during the run writes summary.json (outcome failed, the error) and raises
    RunFailed; SIGINT writes it with outcome interrupted and raises KeyboardInterrupt. The
    outcome (completed, tripped) is in the summary; rthmt_mj.errors maps it to an exit code.
    ``quiet``: no progress line (a campaign shows its own); ``watch``: PLC symbols to record
    every cycle (kind rthmt); ``qtm``: (host, port, allowed client IPs) to stream the optical tracker's frames as
    QTM's real-time server (kind rthmt with tracking)."""
    _preflight(scenario, source, watch)
    path = Path(out_dir) if out_dir else new_run_dir(runs_root, scenario.name or scenario.kind)
    if path.exists() and any(path.iterdir()):
        raise ConfigError(f"output folder {path} exists and is not empty", source, "--out")
    created = not path.exists()
    run = RunDir(path)
    scenario_dict = dataclasses.asdict(scenario)
    # what the run finds, gathered here; _finish writes it as summary.json (record/summary.py)
    summary = {"outcome": "failed", "metrics": {}}
    if watch:
        summary["watched_plc_symbols"] = list(watch)  # columns of the time series
    caught = guard.RunGuard()
    try:
        with caught, _one_blas_thread():
            _execute(scenario, run, summary, viewer, ads, quiet, watch, qtm)
    except ConfigError:
        # found late (while building the run): bad input leaves no folder
        run.remove(created)
        raise
    except BaseException as exc:
        _note_stop(summary, exc)
        summary = _finish(run, summary, caught, scenario_dict, source)
        if isinstance(exc, (KeyboardInterrupt, guard.Terminated)):
            raise KeyboardInterrupt from None
        if not isinstance(exc, Exception):
            raise
        (path / "error.txt").write_text(guard.format_exception(exc), encoding="utf-8")
        raise RunFailed(f"run failed ({path}): {summary['error']}") from None
    summary = _finish(run, summary, caught, scenario_dict, source)
    if report:
        from .record.report import make_html, make_report

        make_report(path)
        make_html(path)
    return path, summary


def _execute(scenario: Scenario, run: RunDir, summary: dict, viewer: Viewer, ads,
             quiet: bool = False, watch=(), qtm=None) -> None:
    path = run.path
    wall = time.perf_counter()
    logger = None
    if viewer.wanted:
        from .record.rerun_log import RerunLogger

        if scenario.kind in DRY_KINDS:
            from .procedures.dry_bench import CHANNELS as channels
        else:  # the loop's layout for the package's coupled DOFs (rthmt_mj/loop/rows.py)
            from .loop.rows import channels_of
            from .rig.package import package_of

            channels = channels_of(package_of(scenario.rig))
        logger = RerunLogger(list(channels), scenario.name,
                             save_path=path / "recording.rrd" if viewer.save else None,
                             spawn=viewer.spawn, connect=viewer.connect, cycle_s=scenario.cycle_s)
    progress = None if quiet else _progress_printer()
    if scenario.kind in DRY_KINDS:
        bench = DryBench(scenario, run.timeseries)
        bench.observer = logger
        try:
            metrics = PROCEDURES[scenario.kind].run(bench, read_timeseries)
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
            summary["warnings"] = [w for w in (bench.rig.spring_out_of_range,) if w]
            summary["rows"] = bench.writer.rows_written
            if logger is not None:
                logger.close()
                summary["rerun_samples"] = logger.counts
    else:
        procedure = PROCEDURES[scenario.kind]
        try:
            if scenario.kind in ("rthmt", "rthmt_2dof"):  # the one loop, any N coupled DOFs
                metrics = procedure.run(scenario, run, observer=logger, progress=progress,
                                        watch=watch, attachments=_attachments(scenario, ads, qtm))
            else:
                metrics = procedure.run(scenario, run)
            summary["metrics"] = metrics
            summary["outcome"] = metrics.get("outcome", "completed")
        except RthmtError as exc:
            summary["error"] = str(exc)
            raise
        finally:
            elapsed = time.perf_counter() - wall
            summary["wall_time_s"] = elapsed
            sim = summary["metrics"].get("simulated_time_s")
            summary["simulated_time_s"] = sim
            if logger is not None:
                logger.close()
                summary["rerun_samples"] = logger.counts
            if progress is not None:
                import sys

                print(file=sys.stderr)


def _attachments(scenario: Scenario, ads, qtm) -> list:
    """The twin mode's servers (rthmt_mj/bridge/attach.py), wired here, outside the engine:
    ``ads`` (ip, port, Symbols[, engine, cpu]), ``qtm`` (host, port, allowed IPs)."""
    from .bridge.attach import AdsServing, QtmStreaming

    out = []
    if qtm is not None:
        out.append(QtmStreaming(scenario.tracking.frame_rate_hz, *qtm))
    if ads is not None:
        out.append(AdsServing(*ads))
    return out


def _one_blas_thread():
    """A run is one thread at the 1 ms pace: BLAS's worker threads only spin between its
    small matrix products (pyproject.toml says what they cost)."""
    from threadpoolctl import threadpool_limits

    return threadpool_limits(limits=1, user_api="blas")


def _note_stop(summary: dict, exc: BaseException) -> None:
    """An interrupt or an exception into the summary, as one line."""
    if isinstance(exc, (KeyboardInterrupt, guard.Terminated)):
        summary["outcome"] = "interrupted"
        summary["error"] = "interrupted (SIGINT)" if isinstance(exc, KeyboardInterrupt) \
            else "interrupted (SIGTERM)"
    else:
        summary["outcome"] = "failed"
        summary.setdefault("error", guard.one_line(exc))


def _finish(run: RunDir, found: dict, caught: "guard.RunGuard", scenario: dict,
            source: str) -> dict:
    """What the run found, with the warnings caught during it, written as summary.json
    (record/summary.py lays it out); no empty timeseries/ left. Returns that summary."""
    found = dict(found)
    if scenario.get("rig", {}).get("package"):
        from .rig.package import load_package, package_summary

        found.setdefault("rig_package", package_summary(load_package(scenario["rig"]["package"])))
    found["warnings"] = list(found.get("warnings", [])) + caught.warnings()
    guard.tidy_timeseries(run.timeseries)
    outcome, metrics = found.pop("outcome"), found.pop("metrics")
    wall_s, sim_s = found.pop("wall_time_s", 0.0), found.pop("simulated_time_s", None)
    summary = build_summary(scenario, source, outcome, metrics, wall_time_s=wall_s,
                            simulated_time_s=sim_s, extra=found,
                            sections=sections_by_kind().get(scenario["kind"], ()))
    run.write_json("summary.json", summary)
    return summary


def run_file(path: str | Path, overrides=(), seed=None, out_dir=None, report=True,
             viewer: Viewer = Viewer(), watch=()):
    scenario = load_scenario(path, overrides, seed)
    source = str(path)
    return run_scenario(scenario, out_dir, source=source, report=report, viewer=viewer,
                        watch=watch)
