"""Speed benchmarks (not timed tests): numbers for the README, measured as ratios in one run."""
from __future__ import annotations

import functools
import time

from .config import build
from .run import _one_blas_thread
from .procedures.dry_bench import DryBench
from .scenario import Scenario
from .shipped import SCENARIOS_DIR


def bench_rig(args) -> dict:
    """Dry rig: drives holding, carriage decaying; physics at its 0.5 ms step, 1 ms cycle.
    Reports simulated seconds per wall second for the rig alone and with the recorder."""
    seconds = args.seconds
    out = {}
    for label, record in (("rig_only", False), ("rig_with_recorder", True)):
        import tempfile
        from pathlib import Path

        with tempfile.TemporaryDirectory() as tmp:
            scenario = build(Scenario, {"kind": "decay", "duration_s": seconds})
            bench = DryBench(scenario, Path(tmp) / "ts" if record else None)
            bench.rig.place_carriage(0.25)
            n = int(round(seconds / scenario.cycle_s))
            if record:
                cycle = bench.cycle
            else:
                cycle = functools.partial(bench.rig.cycle, bench.cmd)
            t0 = time.perf_counter()
            for _ in range(n):
                cycle()
            wall = time.perf_counter() - t0
            bench.close()
        out[f"{label}_real_time_factor"] = round(seconds / wall, 1)
        out[f"{label}_us_per_cycle"] = round(wall / n * 1e6, 2)
    out["physics_step_s"] = scenario.rig.physics_step_s
    out["cycle_s"] = scenario.cycle_s
    return out


def bench_plc(args) -> dict:
    """The dry rig's ST program set (MAIN and the six programs it calls) on one core, after
    its whole start-up (rigs/dry [[start_up]]: RTHMT running, waves on), its drives
    following and its encoder off zero; on each PLC engine (rthmt.plc_engine) in turn."""
    from .loop.plc_setup import package_plc, start_up
    from .rig.drive import STATUS_FOLLOWING
    from .rig.package import load_package, shipped
    from .scenario import load_scenario
    from .shipped import SCENARIOS_DIR

    pkg = load_package(shipped("dry"))
    out = {"load_at_start": _load()}
    for engine in ENGINES:
        plc = package_plc(pkg, engine=engine)
        plc.write_inputs({**{d.signals["status_word"]: STATUS_FOLLOWING for d in pkg.drives},
                          **{d.signals["position"]: 1000 * int(d.side) for d in pkg.drives},
                          pkg.coupled[0].encoder: 12345})
        for step in start_up(pkg, load_scenario(SCENARIOS_DIR / "rthmt_regular.toml")).steps:
            for name, value in step.writes.items():
                plc.write(name, value)
        n = int(args.seconds * 1000)
        t0 = time.perf_counter()
        for _ in range(n):
            plc.scan()
        wall = time.perf_counter() - t0
        out[engine] = {"scans": n, "scans_per_s": round(n / wall),
                       "us_per_scan": round(wall / n * 1e6, 2),
                       "real_time_factor_at_1ms": round(n / wall / 1000, 1)}
    out["load_at_end"] = _load()
    return out


# What each number of `rthmt bench rthmt` includes (printed with the numbers).
RTHMT_INCLUDES = {
    "process_wall_s": "the whole `rthmt run` as a user runs it: interpreter start, imports, "
                      "PLC load/compile, FEM build and kernel load/compile, the loop, the "
                      "numerical reference, summary and report; measured by this process "
                      "around the subprocess",
    "loop_start_s": "process start (kernel start time, rthmt_mj/proctime.py) to the first "
                    "1 ms cycle: start-up alone (summary.json timing.loop_start_s)",
    "loop_start_cpu_s": "the same start-up on the process's CPU time (user + system, all "
                        "threads; summary.json timing.loop_start_cpu_s): what a shared "
                        "machine's load does not inflate",
    "loop_wall_s": "the 1 ms loop alone, with its time-series recording "
                   "(summary.json timing.loop_wall_s)",
    "real_time_factor_loop": "simulated s / loop_wall_s (summary.json timing.real_time_factor_loop)",
    "real_time_factor_process": "simulated s / process_wall_s",
    "numba_cache_files": "numba's cache files (index and compiled kernels) in NUMBA_CACHE_DIR "
                         "after the run: the warm run adds none when every kernel was loaded",
    "plc_cache_files": "files in RTHMT_PLC_CACHE after the run",
}


LOOP_START_TARGET_S = 1.5  # issue 22: a cold `rthmt run` enters its loop within 1.5 s


def _rthmt_engine_runs(engine: str, short: str, path, seconds: float, out: dict) -> None:
    """`bench rthmt`'s cold and warm runs on one PLC engine, in caches of their own."""
    import json
    import os
    import subprocess
    import sys
    import tempfile
    from pathlib import Path

    with tempfile.TemporaryDirectory() as tmp:
        env = dict(os.environ, RTHMT_PLC_CACHE=f"{tmp}/plc", NUMBA_CACHE_DIR=f"{tmp}/numba",
                   RTHMT_FILTER_CACHE=f"{tmp}/filters", RTHMT_CATENARY_CACHE=f"{tmp}/catenary")
        os.makedirs(env["RTHMT_PLC_CACHE"])
        os.makedirs(env["NUMBA_CACHE_DIR"])
        for label in (f"{short} cold", f"{short} warm"):
            run_dir = Path(tmp) / label.replace(" ", "_")
            cmd = [sys.executable, "-m", "rthmt_mj.cli", "run", str(path), "--set",
                   f"duration_s={seconds}", "--set", f"rthmt.plc_engine={engine}",
                   "--out", str(run_dir)]
            t0 = time.perf_counter()
            done = subprocess.run(cmd, env=env, capture_output=True, text=True)
            wall = time.perf_counter() - t0
            summary_path = run_dir / "summary.json"
            if not summary_path.exists():
                out["runs"][label] = {"error": (done.stderr.strip().splitlines() or ["?"])[-1]}
                continue
            timing = json.loads(summary_path.read_text())["timing"]
            sim = timing["simulated_time_s"]
            # the caches after this run: a warm run that compiled nothing adds no file
            numba_files = sorted(p.name for p in Path(env["NUMBA_CACHE_DIR"]).rglob("*.nb*"))
            plc_files = sorted(p.name for p in Path(env["RTHMT_PLC_CACHE"]).rglob("*") if p.is_file())
            out["runs"][label] = {
                "numba_cache_files": len(numba_files),
                "plc_cache_files": len(plc_files),
                "process_wall_s": round(wall, 3),
                "loop_start_s": timing.get("loop_start_s"),
                "loop_start_cpu_s": timing.get("loop_start_cpu_s"),
                "loop_wall_s": timing.get("loop_wall_s"),
                "real_time_factor_loop": timing.get("real_time_factor_loop"),
                "real_time_factor_process": round(sim / wall, 2),
                "exit_code": done.returncode}


def bench_rthmt(args) -> dict:
    """rthmt_regular (two-line deck, 15 kg, 5 s sine) as `python -m rthmt_mj.cli run` in a
    fresh process: cold (empty PLC, numba, force-ring filter and catenary cache folders) and then
    warm (the same folders again), on each PLC engine (rthmt.plc_engine) with caches of its
    own. One run each, not a best of several."""
    import os

    path = SCENARIOS_DIR / "rthmt_regular.toml"
    out = {"simulated_s": args.seconds, "runs": {}, "load_at_start": _load()}
    for engine, short in (("interpreted", "int"), ("compiled", "comp")):
        _rthmt_engine_runs(engine, short, path, args.seconds, out)
    # Python's own bytecode cache is the environment's, in both runs (not emptied for cold)
    out["python_bytecode"] = ("not written (PYTHONDONTWRITEBYTECODE set): every module "
                              "compiled from source in each run"
                              if os.environ.get("PYTHONDONTWRITEBYTECODE") else
                              "the environment's __pycache__ (not emptied for cold)")
    out["target_loop_start_s"] = LOOP_START_TARGET_S
    out["target_met"] = {label: (run.get("loop_start_s") is not None
                                 and run["loop_start_s"] <= LOOP_START_TARGET_S)
                         for label, run in out["runs"].items()}
    out["includes"] = RTHMT_INCLUDES
    out["table"] = _table(out["runs"], RTHMT_INCLUDES) + (
        "\nint = the interpreted PLC, comp = the compiled PLC (rthmt.plc_engine), each with "
        "its own caches."
        f"\ncold = empty PLC, numba, filter and catenary caches (temporary folders); warm = the "
        f"same folders after the cold run. Python bytecode: {out['python_bytecode']}.\n"
        f"load average at the start: {out['load_at_start']}, at the end: {_load()}\n"
        f"target loop_start_s <= {LOOP_START_TARGET_S} s: " + ", ".join(
            f"{label} {'met' if ok else 'NOT met'}" for label, ok in out["target_met"].items()))
    return out


def _table(runs: dict, includes: dict) -> str:
    """Rows: the measured quantities; columns: the runs; then what each row includes."""
    labels = list(runs)
    lines = [f"{'':26s}" + "".join(f"{lab:>10s}" for lab in labels)]
    for key in includes:
        cells = []
        for lab in labels:
            value = runs[lab].get(key, runs[lab].get("error", "-"))
            cells.append(f"{value:>10}" if not isinstance(value, str) else f"{value[:9]:>10s}")
        lines.append(f"{key:26s}" + "".join(cells))
    lines.append("")
    lines += [f"{key}: {text}" for key, text in includes.items()]
    return "\n".join(lines)


def _hybrid(scenario, writer):
    """The scenario's hybrid loop, built (PLC compiled or loaded, FEM built and warmed up),
    and the channels it records (its rig package's coupled DOFs)."""
    from .loop.hybrid import HybridRun

    run = HybridRun(scenario, writer)
    return run, run.channels


ENGINES = ("interpreted", "compiled")  # the PLC's engines (rthmt.plc_engine), side by side


def bench_loop(args) -> dict:
    """A scenario's hybrid loop alone (default rthmt_regular), in this process after building
    the run, recording its time series as `rthmt run` does; no reference, no summary. Each
    PLC engine (rthmt.plc_engine: the interpreter, the compiled path) in turn, in one run.
    ``build_s``: building the run (PLC parse or cache load, the compiled kernel's numba
    compile or cache load, the FEM), the first engine also paying the process's imports. With
    ``--profile`` a second run per engine, instrumented (rthmt_mj/profile.py), gives the
    per-cycle cost of each part; the first run's factor is the one without instrumentation."""
    import tempfile
    from pathlib import Path

    from . import profile
    from .record.timeseries import TimeSeriesWriter
    from .scenario import load_scenario

    path = args.scenario or SCENARIOS_DIR / "rthmt_regular.toml"
    out = {"scenario": str(path), "overrides": list(args.set), "simulated_s": args.seconds,
           "load_at_start": _load()}
    modes = ("plain", "profiled") if args.profile else ("plain",)
    lines = []
    with tempfile.TemporaryDirectory() as tmp, _one_blas_thread():  # as `rthmt run`
        for engine in ENGINES:
            scenario = load_scenario(path, [*args.set, f"duration_s={args.seconds}",
                                            f"rthmt.plc_engine={engine}"])
            res = out[engine] = {}
            for mode in modes:
                b0 = time.perf_counter()
                run, channels = _hybrid(scenario, None)
                build_s = time.perf_counter() - b0
                run.writer = TimeSeriesWriter(Path(tmp) / f"{engine}_{mode}", channels)
                prof = profile.instrument(run) if mode == "profiled" else None
                t0, c0 = time.perf_counter(), time.process_time()
                result = run.run()
                run.writer.close()  # the last part's flush, as `rthmt run` does
                wall, cpu = time.perf_counter() - t0, time.process_time() - c0
                cycles = run.writer.rows_written
                sim = cycles * scenario.cycle_s
                res[mode] = {"outcome": result.outcome, "build_s": round(build_s, 3),
                             "loop_wall_s": round(wall, 3),
                             "real_time_factor_loop": round(sim / wall, 2),
                             "us_per_cycle": round(wall / cycles * 1e6, 2),
                             # the CPU time this process got: on a loaded machine the wall
                             # also holds the waits for a core
                             "loop_cpu_s": round(cpu, 3),
                             "real_time_factor_loop_cpu": round(sim / cpu, 2),
                             "fem_steps": result.fem_steps}
                if prof is not None:
                    res["profile"] = profile.table(prof, wall, cycles, result.fem_steps)
                    res["plc_scan_us"] = res["profile"]["parts"]["PLC scan"]["us_per_cycle"]
            lines += [f"{engine} {mode}: loop {res[mode]['real_time_factor_loop']}x real time, "
                      f"{res[mode]['us_per_cycle']} us a cycle; on its CPU time "
                      f"{res[mode]['real_time_factor_loop_cpu']}x ({res[mode]['outcome']}, "
                      f"{res[mode]['fem_steps']} FEM steps); run built in "
                      f"{res[mode]['build_s']} s" for mode in modes]
    a, b = (out[e]["plain"] for e in ENGINES)
    out["compiled_over_interpreted"] = {
        "real_time_factor_loop": round(b["real_time_factor_loop"] / a["real_time_factor_loop"], 2),
        "real_time_factor_loop_cpu": round(b["real_time_factor_loop_cpu"]
                                           / a["real_time_factor_loop_cpu"], 2)}
    lines.append(f"compiled / interpreted (plain, one run): "
                 f"{out['compiled_over_interpreted']['real_time_factor_loop']}x on the wall, "
                 f"{out['compiled_over_interpreted']['real_time_factor_loop_cpu']}x on CPU time")
    lines.append(f"load average at the start: {out['load_at_start']}, at the end: {_load()}")
    if args.profile:
        for engine in ENGINES:
            lines += ["", f"{engine}:", profile.format_table(out[engine]["profile"])]
    out["table"] = "\n".join([f"{path} {' '.join(args.set)} {args.seconds} s"] + lines)
    return out


def _load() -> str:
    try:
        return " ".join(open("/proc/loadavg").read().split()[:3])
    except OSError:
        return "?"


def bench_sweep(args) -> dict:
    """A 16-run campaign (dry-rig decays, 4 masses x 4 seeds) with 1 and with 2 workers."""
    import tempfile
    from pathlib import Path

    from .campaign.runner import run_campaign
    from .campaign.spec import load_campaign

    with tempfile.TemporaryDirectory() as tmp:
        spec = Path(tmp) / "bench.toml"
        spec.write_text(f'name = "bench"\nscenario = "{SCENARIOS_DIR / "decay.toml"}"\n'
                        f'overrides = ["duration_s={args.seconds}"]\nseeds = 4\n'
                        'metrics = ["natural_period_s"]\n[grid]\n'
                        '"rig.carriage_mass_kg" = [10.0, 15.0, 20.0, 25.0]\n')
        campaign = load_campaign(spec)
        out = {}
        for workers in (1, 2):
            t0 = time.perf_counter()
            run_campaign(campaign, Path(tmp) / f"w{workers}", workers)
            out[f"wall_s_{workers}_worker{'s' if workers > 1 else ''}"] = round(time.perf_counter() - t0, 2)
    out["ratio_2_to_1"] = round(out["wall_s_2_workers"] / out["wall_s_1_worker"], 3)
    out["runs"] = 16
    return out


def bench_rerun(args) -> dict:
    """rthmt_regular's hybrid loop (in this process, after building the run: no PLC compile, no
    kernel load) with and without the Rerun recording to an .rrd file, alternating, two runs
    each. The headline factors are each mode's total simulated time over its total wall (the
    mean of the two runs, not the best); each run's own factor is reported too."""
    import tempfile
    from pathlib import Path

    from .loop.hybrid import CHANNELS, HybridRun
    from .record.rerun_log import RerunLogger
    from .scenario import load_scenario

    path = SCENARIOS_DIR / "rthmt_regular.toml"
    scenario = load_scenario(path, [f"duration_s={args.seconds}"])
    walls = {"without": [], "with": []}
    with tempfile.TemporaryDirectory() as tmp, _one_blas_thread():  # as `rthmt run`
        for i in range(2):
            for mode in ("without", "with"):
                run = HybridRun(scenario)
                if mode == "with":
                    run.observer = RerunLogger(list(CHANNELS), "bench",
                                               save_path=Path(tmp) / f"r{i}.rrd")
                t0 = time.perf_counter()
                run.run()
                if run.observer is not None:
                    run.observer.close()
                walls[mode].append(time.perf_counter() - t0)
    rtf = {m: args.seconds * len(w) / sum(w) for m, w in walls.items()}
    return {"real_time_factor_without_mean_of_2": round(rtf["without"], 1),
            "real_time_factor_with_rerun_mean_of_2": round(rtf["with"], 1),
            "ratio_mean_of_2": round(rtf["with"] / rtf["without"], 3),
            "real_time_factor_each_run_without": [round(args.seconds / w, 1) for w in walls["without"]],
            "real_time_factor_each_run_with_rerun": [round(args.seconds / w, 1) for w in walls["with"]],
            "load_average": _load(),
            "includes": "the 1 ms loop alone (HybridRun.run), in this process, two runs a mode "
                        "alternating, the factors over both runs' total wall (no best-of); not "
                        "the PLC compile, the kernel load, the reference or the summary"}


def bench_ads_hold(args) -> dict:
    """The real-time twin held with the ADS bridge on loopback for ``args.hold`` seconds of a
    full RTHMT run (rthmt_regular: the bridge computes the FEM, the twin's loop on CPU 0, the
    ADS server and the bridge on CPU 1): the twin's 1 ms cycles paced, how many started more
    than 0.5 ms late (target: at most 0.1 %), its overruns and worst lateness; the bridge's
    link steps and those that missed the 8 ms link step; the run's outcome (a lost link step
    run trips the PLC's watchdog); the load average. With ``--loaded``: the same with one
    busy process per core beside it, to show what degrades and how it is reported."""
    import json
    import os
    import subprocess
    import sys
    import tempfile
    from pathlib import Path

    exe = [sys.executable, "-m", "rthmt_mj.cli"]
    out = {"hold_s": args.hold, "loaded": bool(args.loaded), "load_before": os.getloadavg()}
    hogs = []
    with tempfile.TemporaryDirectory() as tmp:
        try:
            if args.loaded:  # bounded: killed below, and each ends by itself after the hold
                hogs = [subprocess.Popen([sys.executable, "-c", "import time\n"
                                          f"end = time.monotonic() + {args.hold + 60}\n"
                                          "while time.monotonic() < end: pass"])
                        for _ in range(os.cpu_count() or 1)]
            twin = subprocess.Popen(
                exe + ["twin", str(SCENARIOS_DIR / "rthmt_regular.toml"), "--set",
                       f"duration_s={args.hold}", "--set", "reference.enabled=false",
                       "--out", f"{tmp}/twin", "--no-report", "--cpu", "0", "--ads-cpu", "1"],
                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
            bridge = subprocess.run(
                exe + ["bridge", str(SCENARIOS_DIR / "rthmt_regular.toml"), "--ams-net-id",
                       "127.0.0.1.1.1", "--cpu", "1", "--json-out", f"{tmp}/bridge.json"],
                capture_output=True, text=True)
            twin.wait()
        finally:
            for hog in hogs:
                hog.kill()
                hog.wait()
        summary_path = Path(tmp) / "twin" / "summary.json"
        summary = json.loads(summary_path.read_text()) if summary_path.exists() else {}
        b = Path(tmp) / "bridge.json"
        bridge_stats = json.loads(b.read_text()) if b.exists() else {
            "error": (bridge.stderr.strip().splitlines() or ["?"])[-1]}
    out["load_after"] = os.getloadavg()
    out["twin_outcome"] = summary.get("outcome")
    out["twin_trip_cause"] = summary.get("trip_cause")
    out["twin_pacing"] = summary.get("metrics", {}).get("pacing")
    out["bridge"] = {k: bridge_stats.get(k) for k in ("steps", "overruns", "late_steps", "step_p50_ms",
                                                      "step_p99_ms", "error") if k in bridge_stats}
    pacing = out["twin_pacing"] or {}
    out["target_late_fraction_max"] = 0.001
    out["meets_target"] = bool(pacing) and pacing.get("late_fraction", 1.0) <= 0.001 and \
        out["twin_outcome"] == "completed" and not bridge_stats.get("overruns")
    return out


def bench_ads(args) -> dict:
    """ADS round trip on loopback against the running twin, per configuration: rthmt_mj's
    AMS server or pyads' test server, with the twin's loop on one CPU and the ADS server and
    the bridge together on the other, or unpinned. Each: `rthmt twin` (RTHMT not started, the
    force 0 N) and `rthmt bridge --roundtrip-bench` over ``args.steps`` 1 ms steps."""
    import json
    import os
    import subprocess
    import sys
    import tempfile
    from pathlib import Path

    if getattr(args, "hold", 0):
        return bench_ads_hold(args)
    scenario = SCENARIOS_DIR / "rthmt_regular.toml"
    exe = [sys.executable, "-m", "rthmt_mj.cli"]
    two = (os.cpu_count() or 1) >= 2
    configs = [("rthmt", True), ("pyads", True), ("rthmt", False)] if two else [("rthmt", False), ("pyads", False)]
    out = {}
    with tempfile.TemporaryDirectory() as tmp:
        for engine, pinned in configs:
            name = f"{engine}_{'pinned' if pinned else 'unpinned'}"
            duration = args.steps * 0.001 + 12.0
            twin = subprocess.Popen(
                exe + ["twin", str(scenario), "--set", f"duration_s={duration}", "--set",
                       "reference.enabled=false", "--set", "rthmt.run_s=1e9", "--set",
                       "rthmt.waves=\"none\"", "--out", f"{tmp}/{name}", "--no-report",
                       "--ads-server", engine] + (["--cpu", "0", "--ads-cpu", "1"] if pinned else []),
                stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
            result = Path(tmp) / f"{name}.json"
            bridge = subprocess.run(
                exe + ["bridge", "--ams-net-id", "127.0.0.1.1.1", "--roundtrip-bench", "--steps",
                       str(args.steps), "--step-s", "0.001", "--json-out", str(result)]
                + (["--cpu", "1"] if pinned else []), capture_output=True, text=True)
            twin.wait()
            if bridge.returncode != 0 or not result.exists():
                out[name] = {"error": (bridge.stderr.strip().splitlines() or ["?"])[-1]}
                continue
            r = json.loads(result.read_text())
            out[name] = {"p50_ms": round(r["roundtrip_p50_ms"], 3),
                         "p99_ms": round(r["roundtrip_p99_ms"], 3), "late_steps": r["overruns"]}
    return out


BENCHES = {"ads": bench_ads, "loop": bench_loop, "rerun": bench_rerun, "rig": bench_rig, "plc": bench_plc, "rthmt": bench_rthmt, "sweep": bench_sweep}
