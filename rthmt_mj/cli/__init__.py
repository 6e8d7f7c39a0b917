"""Command line: parses arguments and hands off to plain functions; errors become one line on
stderr and a non-zero exit, never a traceback. The top room: it may import every other, and
none imports it. fem.py and plc.py register those rooms' sub-commands."""
from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

# No command renders with MuJoCo's OpenGL: without this its import loads GLFW (about 0.2 s of
# every start-up, issue 22). A MUJOCO_GL the user set is kept.
os.environ.setdefault("MUJOCO_GL", "disable")

from .. import proctime  # noqa: F401 - anchors process_age_s's fallback clock early
from ..shipped import deck_file, example_file
from ..errors import (EXIT_BAD_INPUT, EXIT_BROKEN_PIPE, EXIT_FAILED, EXIT_INTERRUPTED, ConfigError, RthmtError,
                     outcome_exit_code)


def _cmd_run(args) -> int:
    from ..run import run_file

    from ..run import Viewer

    viewer = Viewer(save=args.rerun, spawn=args.rerun_spawn, connect=args.rerun_connect)
    path, summary = run_file(args.scenario, args.set, args.seed, args.out,
                             report=not args.no_report, viewer=viewer, watch=args.watch)
    print(f"run folder: {path}")
    print(f"outcome: {summary['outcome']}")
    if summary.get("trip_cause"):
        print(f"  cause: {summary['trip_cause']} (at {summary.get('trip_time_s')} s)")
    found = summary["metrics"].get("trip_analysis")
    if isinstance(found, dict) and found.get("text"):
        print(f"  why: {found['text']}")  # classified from the run's own series
    for key, value in summary["metrics"].items():
        if key != "trip_analysis":
            print(f"  {key}: {value}")
    for warning in summary.get("warnings", []):
        print(f"  warning: {warning}")
    from ..warm import warm_in_background

    log = warm_in_background()  # an install's first run: the other caches, behind it
    if log is not None:
        print(f"filling the caches of the shipped rigs and scenarios in the background "
              f"(rthmt warm; log: {log})")
    return outcome_exit_code(summary["outcome"])  # docs/reference/exit-codes.md


def _cmd_warm(args) -> int:
    from ..warm import warm

    rows = warm(progress=None if args.quiet else print)
    print(f"rthmt warm: {len(rows)} steps, {sum(r['cpu_s'] for r in rows):.1f} s CPU")
    return 0


def _csv(text: str | None) -> list[str] | None:
    return [t.strip() for t in text.split(",") if t.strip()] if text else None


def _cmd_twin(args) -> int:
    from ..bridge.symbols import load_symbols
    from ..run import run_scenario
    from ..scenario import load_scenario

    from ..pacing import pin_cpu

    import ipaddress

    from ..bridge.ams_server import net_id_bytes

    try:
        loopback = ipaddress.ip_address(args.ip).is_loopback
        for net_id in [args.ams_net_id, *(_csv(args.ads_allow_net_ids) or [])]:
            net_id_bytes(net_id)
        for ip in _csv(args.ads_allow) or []:
            ipaddress.ip_address(ip)
    except ValueError as exc:
        raise ConfigError(str(exc), "<command line>") from None
    if not loopback and not args.ads_allow:
        raise ConfigError(f"binding ADS to {args.ip} (not loopback) needs --ads-allow "
                          "IP[,IP...]: ADS has no authentication", "<command line>", "--ip")
    load_symbols(args.symbols)  # a symbol file's own errors first
    scenario = load_scenario(args.scenario, args.set, args.seed)
    if scenario.kind not in ("rthmt", "rthmt_2dof"):
        raise RthmtError(f"{args.scenario}: the twin serves ADS for an RTHMT run only (kind = "
                         f"\"rthmt\"), not {scenario.kind}")
    from ..bridge.symbols import symbols_of
    from ..rig.package import package_of

    # the rig package's symbols (every coupled DOF, its [link]), renamed by --symbols
    symbols = load_symbols(args.symbols, symbols_of(package_of(scenario.rig)))
    qtm = None
    if args.qtm_port is not None:
        from ..rig.optical import uses_tracking
        from ..rig.package import in_water

        if not 0 <= args.qtm_port <= 65535:
            raise ConfigError("must be a TCP port, 0 to 65535", "<command line>", "--qtm-port")
        if not uses_tracking(scenario.tracking, in_water(scenario.rig)):
            raise ConfigError("streaming QTM needs the optical tracker: set tracking.sensor = "
                              "\"tracking\" (or a hull in water)", "<command line>", "--qtm-port")
        try:
            qtm_loopback = ipaddress.ip_address(args.qtm_ip).is_loopback
        except ValueError as exc:
            raise ConfigError(str(exc), "<command line>", "--qtm-ip") from None
        if not qtm_loopback and not args.ads_allow:
            raise ConfigError(f"binding QTM to {args.qtm_ip} (not loopback) needs --ads-allow "
                              "IP[,IP...]: QTM's RT protocol has no authentication",
                              "<command line>", "--qtm-ip")
        qtm = (args.qtm_ip, args.qtm_port, _csv(args.ads_allow))
    pin_cpu(args.cpu)
    path, summary = run_scenario(scenario, args.out, source=str(args.scenario),
                                 report=not args.no_report, qtm=qtm,
                                 ads=(args.ip, args.ads_port, symbols,
                                      args.ads_server, args.ads_cpu, args.ams_net_id,
                                      _csv(args.ads_allow), _csv(args.ads_allow_net_ids)))
    print(f"run folder: {path}")
    print(f"outcome: {summary['outcome']}")
    if summary.get("trip_cause"):
        print(f"  cause: {summary['trip_cause']}")
    return outcome_exit_code(summary["outcome"])


def _bridge_scenario(args):
    """The scenario the bridge couples: the one named, or, with --package alone, the default
    RTHMT scenario on that rig package; --deck, --backend, --step-s, --substeps and
    --length-scale are --set's of fem.deck, fem.backend, link.step_s, link.substeps and
    scale.length. Without either, the default scenario (the dry rig)."""
    import tempfile

    from ..scenario import load_scenario

    sets = list(args.set)
    for value, key in ((args.deck, "fem.deck"), (args.backend, "fem.backend"),
                       (args.step_s, "link.step_s"), (args.substeps, "link.substeps"),
                       (args.length_scale, "scale.length"), (args.package, "rig.package")):
        if value is not None:
            sets.append(f"{key}={json.dumps(str(value) if isinstance(value, Path) else value)}")
    if args.scenario is not None:
        if args.package is not None:
            raise ConfigError("give a scenario or --package, not both (the scenario names its "
                              "rig package)", "<command line>", "--package")
        return load_scenario(args.scenario, sets, args.seed)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "bridge.toml"
        path.write_text('kind = "rthmt"\n')
        try:
            return load_scenario(path, sets, args.seed)
        except ConfigError as exc:
            # the scenario is the command line's (--package, --deck, --set): say so
            text = str(exc).replace(f"{path} (with --set)", "<command line>")
            raise RthmtError(text.replace(str(path), "<command line>")) from None


def _cmd_bridge(args) -> int:
    from ..bridge.client import BridgeConfig, BridgeFault, roundtrip_bench, run_bridge, write_json
    from ..bridge.symbols import load_symbols, symbols_of
    from ..pacing import pin_cpu
    from ..rig.package import package_of

    pin_cpu(args.cpu)  # before pyads starts its receive thread, which inherits it
    if args.length_scale is not None and not args.length_scale > 0:
        raise ConfigError("must be > 0", "<command line>", "--length-scale")
    load_symbols(args.symbols)  # a symbol file's own errors first
    scenario = _bridge_scenario(args)
    symbols = load_symbols(args.symbols, symbols_of(package_of(scenario.rig)))
    cfg = BridgeConfig(args.ams_net_id, scenario, args.ip, args.port, args.steps,
                       args.max_late_steps, args.inject_nan_at, args.inject_late_at,
                       symbols=symbols)
    try:
        if args.roundtrip_bench:
            result = roundtrip_bench(cfg, args.steps)
        else:
            result = run_bridge(cfg)
    except BridgeFault as exc:
        print(f"rthmt bridge: fault: {exc}", file=sys.stderr)
        if args.json_out:
            write_json(args.json_out, {"fault": str(exc), "exit_code": exc.code})
        return exc.code
    if args.json_out:
        write_json(args.json_out, result)
    print(json.dumps(result, indent=2))
    return 0


def _cmd_view(args) -> int:
    from ..record.viewer import no_display_hint, open_native, serve_web

    rrd = args.run_dir / "recording.rrd"
    if not rrd.exists():
        raise RthmtError(f"{rrd}: no recording (run the scenario with --rerun)")
    if args.web:
        return serve_web(rrd, args.bind, args.web_port, args.grpc_port)
    hint = no_display_hint()
    if hint:
        raise RthmtError(hint)
    return open_native(rrd)


def _cmd_keys(args) -> int:
    from ..procedures import sections_by_kind
    from ..scenario.keys import calibrated, format_calibrated, format_keys, keys

    if args.calibrated:
        print(format_calibrated(calibrated()), end="")
        return 0
    print(format_keys(keys(args.section, args.kind, sections_by_kind())), end="")
    return 0


def _cmd_report(args) -> int:
    from ..record.report import make_html, make_report

    if not (args.run_dir / "summary.json").exists():
        raise RthmtError(f"{args.run_dir}: not a run folder (no summary.json)")
    print(make_report(args.run_dir))
    print(make_html(args.run_dir))
    return 0


def _cmd_bench(args) -> int:
    from .. import bench

    result = bench.BENCHES[args.what](args)
    if args.json:
        print(json.dumps(result, indent=2))
    elif "table" in result:  # a benchmark that says what each of its numbers includes
        print(result["table"])
    else:
        for key, value in result.items():
            print(f"{key}: {value}")
    return 0


def _cmd_sweep(args) -> int:
    from ..campaign.results import results_table
    from ..campaign.runner import run_campaign
    from ..campaign.spec import load_campaign
    from ..progress import Progress

    campaign = load_campaign(args.campaign)
    out = args.out or Path("runs") / f"campaign-{campaign.name}"
    bar = Progress("sweep", len(campaign.runs))
    bar.stage("runs done")

    def progress(done, total, wall):
        bar.advance(done - bar.done)

    table, rows, interrupted = run_campaign(campaign, out, args.workers, args.scheduler,
                                            progress)
    bar.close()
    failed = [r for r in rows if r["status"] == "failed"]
    print(results_table(rows, campaign.metrics), end="")
    print(f"campaign folder: {out}")
    print(f"table: {table} ({len(rows)} of {len(campaign.runs)} runs, {len(failed)} failed, "
          f"{sum(1 for r in rows if r.get('reused'))} reused)")
    for r in failed:
        print(f"  failed {r['run_id']}: {r['error']}")
    from ..campaign.runner import unknown_metrics

    missing, known = unknown_metrics(campaign, out, rows)
    for metric in missing:
        print(f"rthmt: warning: {args.campaign}: key 'metrics': {metric!r} is in no run's "
              f"summary.json (known: {', '.join(known)})", file=sys.stderr)
    if interrupted:
        print("rthmt: interrupted: finished runs are kept; run the same command to resume",
              file=sys.stderr)
        return EXIT_INTERRUPTED
    return EXIT_FAILED if failed else 0  # tripped runs are results, not failures


def _cmd_compare(args) -> int:
    from ..compare import load_comparison, load_critical_mass_spec, markdown_table, run_comparison

    name, _, metrics, _ = load_comparison(args.comparison)  # all cases checked first
    spec = load_critical_mass_spec(args.comparison)
    if spec is not None:
        metrics = list(metrics) + [spec.metric(v) for v in spec.latencies_s
                                   if spec.metric(v) not in metrics]
    out = args.out or Path("runs") / f"compare-{name}"
    rows = run_comparison(args.comparison, out, workers=args.workers)
    print(f"comparison folder: {out}")
    print(markdown_table(rows, metrics), end="")
    failed = []
    for row in rows:  # each case's outcome is in its folder's summary.json
        summary = json.loads((out / row["folder"] / "summary.json").read_text())
        if summary.get("outcome") == "failed":
            failed.append(row["label"])
            print(f"  failed {row['label']}: {summary.get('error')}")
    return EXIT_FAILED if failed else 0


def _cmd_rig(args) -> int:
    """`rthmt rig check DIR` (every problem one line, exit 2) and `rthmt rig new NAME`."""
    if args.rig_command == "new":
        from ..rig.new import new_package

        folder = new_package(args.name, args.from_rig)
        print(f"rig package {folder} (from {args.from_rig}); next: rthmt rig check {folder}")
        return 0
    from ..rig_check import check_package
    from ..rig.package import shipped

    package = args.package
    if not (package / "rig.toml").exists() and len(package.parts) == 1 \
            and (shipped(package.name) / "rig.toml").is_file():
        package = shipped(package.name)  # a shipped package by name: rthmt rig check dry
    problems = check_package(package)
    for line in problems:
        print(line)
    if problems:
        print(f"rthmt rig check: {len(problems)} problem(s)", file=sys.stderr)
        return EXIT_BAD_INPUT
    print(f"rthmt rig check: {package} passes (model, PLC, I/O map, coupled DOFs, link "
          "symbols; 1 s with the drives off)")
    return 0


def _cmd_examples(args) -> int:
    """`rthmt examples`: the shipped examples by name; `rthmt examples DIR`: copies of them."""
    from ..shipped import copy_examples, scenario_names

    if args.dir is None:
        for folder, what in (("", "scenarios (rthmt run NAME)"),
                             ("campaigns", "campaigns (rthmt sweep NAME)"),
                             ("comparisons", "comparisons (rthmt compare NAME)")):
            print(f"{what}: {', '.join(scenario_names(folder))}")
        return 0
    written = copy_examples(args.dir)
    print(f"copied {len(written)} files into {args.dir}; e.g. rthmt run "
          f"{args.dir / 'rthmt_regular.toml'}")
    return 0


def _cmd_design(args) -> int:
    from ..design.check import FAIL, design_check, format_table
    from ..errors import EXIT_DESIGN_FAILED
    from ..scenario import load_scenario

    from ..run import _preflight

    scenario = load_scenario(args.scenario, args.set)
    _preflight(scenario, str(args.scenario))  # the checks `rthmt run` makes: deck, rig, limits
    result = design_check(scenario)
    print(json.dumps(result, indent=2) if args.json else format_table(result), end="\n" if args.json else "")
    return EXIT_DESIGN_FAILED if result["status"] == FAIL else 0  # docs/reference/exit-codes.md


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="rthmt", description="Twin of a real-time hybrid "
                                     "model testing rig for deep-water moored floaters.")
    sub = parser.add_subparsers(dest="command", required=True)

    run = sub.add_parser("run", help="run a scenario: a file, or a shipped one by name "
                         "(rthmt examples lists them)")
    run.add_argument("scenario", type=example_file())
    run.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                     help="override a scenario key, e.g. rig.carriage_mass_kg=5 (repeatable); "
                          "every key, its unit and default: rthmt keys [SECTION]")
    run.add_argument("--seed", type=int, default=None)
    run.add_argument("--out", type=Path, default=None, help="run folder (default: runs/...)")
    run.add_argument("--no-report", action="store_true", help="skip report.png/.html")
    run.add_argument("--rerun", action="store_true", help="write recording.rrd in the run folder")
    run.add_argument("--rerun-spawn", action="store_true", help="open the Rerun viewer live")
    run.add_argument("--rerun-connect", default=None, metavar="ADDR",
                     help="stream to a running viewer, e.g. rerun+http://127.0.0.1:9876/proxy")
    run.add_argument("--watch", action="append", default=[], metavar="SYMBOL",
                     help="record a PLC symbol (PROGRAM.var or LIST.var) every cycle into the time "
                          "series, as a column of its name (repeatable; kind rthmt)")
    run.epilog = "Scenario keys for --set: `rthmt keys` (all), `rthmt keys SECTION`, " \
                 "`rthmt keys --kind KIND`."
    run.set_defaults(func=_cmd_run)

    keys = sub.add_parser("keys", help="list the scenario keys (for --set and scenario files): "
                          "type, default, unit, documentation")
    keys.add_argument("section", nargs="?", default=None,
                      help="one section (rig, drive, link, rthmt, ...; top: the top-level keys)")
    keys.add_argument("--kind", default=None, help="the sections a kind of run reads")
    keys.add_argument("--calibrated", action="store_true",
                      help="the calibrated keys, each with the target it was calibrated on")
    keys.set_defaults(func=_cmd_keys)

    twin = sub.add_parser("twin", help="run the twin (rig + PLC) in real time, serving its "
                          "PLC over ADS for `rthmt bridge`")
    twin.add_argument("scenario", type=example_file())
    twin.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    twin.add_argument("--seed", type=int, default=None)
    twin.add_argument("--out", type=Path, default=None)
    twin.add_argument("--ip", default="127.0.0.1")
    twin.add_argument("--ads-port", type=int, default=48898, help="AMS/TCP port")
    twin.add_argument("--symbols", type=Path, default=None, help="symbol names (TOML)")
    twin.add_argument("--ads-server", choices=["rthmt", "pyads"], default="rthmt",
                      help="the AMS/TCP server: rthmt_mj's (default) or pyads' test server")
    twin.add_argument("--ams-net-id", default="127.0.0.1.1.1",
                      help="the AMS net id the twin answers to (the bridge's --ams-net-id)")
    twin.add_argument("--ads-allow", default=None, metavar="IP[,IP...]",
                      help="client addresses let in; required for an --ip other than "
                      "loopback (ADS has no authentication)")
    twin.add_argument("--ads-allow-net-ids", default=None, metavar="ID[,ID...]",
                      help="client AMS net ids let in (TwinCAT's routes)")
    twin.add_argument("--cpu", type=int, default=None, help="run the twin's loop on this CPU")
    twin.add_argument("--ads-cpu", type=int, default=None,
                      help="run the ADS server on this CPU (the bridge's, on loopback)")
    twin.add_argument("--qtm-port", type=int, default=None,
                      help="also stream the optical tracker's frames as QTM's real-time server "
                           "(TCP, QTM's default is 22223; read by Qualisys' qtm-rt)")
    twin.add_argument("--qtm-ip", default="127.0.0.1",
                      help="address of the QTM stream (not loopback: only --ads-allow clients)")
    twin.add_argument("--no-report", action="store_true")
    twin.set_defaults(func=_cmd_twin)

    bridge = sub.add_parser("bridge", help="the FEM as the numerical side of a PLC over ADS: "
                            "the loop's FEM coupling of a scenario or a rig package")
    bridge.add_argument("scenario", nargs="?", type=example_file(), default=None,
                        help="the scenario the twin or the rig runs (its rig package, deck, "
                             "link and scales)")
    bridge.add_argument("--package", default=None, metavar="DIR",
                        help="a rig package (folder or shipped name) instead of a scenario: "
                             "its [[coupled]] DOFs and [link], the default RTHMT scenario's "
                             "deck and link unless --deck/--set say otherwise")
    bridge.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    bridge.add_argument("--seed", type=int, default=None)
    bridge.add_argument("--ams-net-id", required=True)
    bridge.add_argument("--ip", default="127.0.0.1")
    bridge.add_argument("--port", type=int, default=851, help="AMS port of the PLC runtime")
    bridge.add_argument("--deck", type=deck_file, default=None,
                        help="a MoorDyn deck file, or a shipped deck by name")
    bridge.add_argument("--backend", choices=("rthmt", "moordyn"), default=None,
                        help="the numerical substructure: our FEM or MoorDyn (worker process)")
    bridge.add_argument("--symbols", type=Path, default=None,
                        help="rename the package's symbols (a TOML file: bridge/symbols.py)")
    bridge.add_argument("--steps", type=int, default=0,
                        help="link steps (0: until the PLC ends the run)")
    bridge.add_argument("--step-s", type=float, default=None,
                        help="link step, model time (link.step_s)")
    bridge.add_argument("--substeps", type=int, default=None, help="link.substeps")
    bridge.add_argument("--max-late-steps", type=int, default=25)
    bridge.add_argument("--inject-nan-at", type=int, default=None,
                        help="fault test: NaN from link step N")
    bridge.add_argument("--inject-late-at", type=int, default=None,
                        help="fault test: every step from N misses the link step")
    bridge.add_argument("--roundtrip-bench", action="store_true",
                        help="measure the read/write round trip over --steps steps, no FEM")
    bridge.add_argument("--json-out", type=Path, default=None)
    bridge.add_argument("--length-scale", type=float, default=None,
                        help="the PLC's scaleDisp (lambda, scale.length): the scenario's")
    bridge.add_argument("--cpu", type=int, default=None,
                        help="run the bridge on this CPU (on loopback: the twin's --ads-cpu)")
    bridge.set_defaults(func=_cmd_bridge)

    view = sub.add_parser("view", help="open a finished run's Rerun recording (--web: in a "
                          "browser, for machines without a display)")
    view.add_argument("run_dir", type=Path)
    view.add_argument("--web", action="store_true",
                      help="serve Rerun's web viewer over HTTP instead of opening the native one")
    view.add_argument("--bind", default="127.0.0.1",
                      help="address to serve on (0.0.0.0: every interface)")
    view.add_argument("--web-port", type=int, default=9090, help="HTTP port of the web viewer")
    view.add_argument("--grpc-port", type=int, default=9876,
                      help="port of the gRPC server holding the recording")
    view.set_defaults(func=_cmd_view)

    report = sub.add_parser("report", help="make report.png and report.html of a run again")
    report.add_argument("run_dir", type=Path)
    report.set_defaults(func=_cmd_report)

    sweep = sub.add_parser("sweep", help="run a campaign: a file, or a shipped one by name")
    sweep.add_argument("campaign", type=example_file("campaigns"))
    sweep.add_argument("--workers", type=int, default=1, help="local process pool size")
    sweep.add_argument("--scheduler", default=None, help="Dask scheduler, tcp://HOST:PORT")
    sweep.add_argument("--out", type=Path, default=None, help="campaign folder "
                       "(default runs/campaign-NAME; rerunning resumes it)")
    sweep.set_defaults(func=_cmd_sweep)

    compare = sub.add_parser("compare", help="run the cases of a comparison (a file, or a "
                             "shipped one by name): one table, one plot")
    compare.add_argument("comparison", type=example_file("comparisons"))
    compare.add_argument("--out", type=Path, default=None,
                         help="folder (default runs/compare-NAME); finished cases are reused")
    compare.add_argument("--workers", type=int, default=1,
                         help="cases run in parallel processes (default 1)")
    compare.set_defaults(func=_cmd_compare)

    design = sub.add_parser("design", help="the design check before the first run: strokes, "
                            "forces, stiffness, friction, stability margins against the rig's "
                            "limits (docs/explanation/design-check.md)")
    design.add_argument("scenario", type=example_file())
    design.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    design.add_argument("--json", action="store_true", help="the lines as JSON")
    design.set_defaults(func=_cmd_design)

    bench = sub.add_parser("bench", help="speed benchmarks")
    bench.add_argument("what", choices=["rig", "plc", "rthmt", "loop", "sweep", "rerun", "ads"])
    bench.add_argument("--steps", type=int, default=10000, help="ads: round trips per configuration")
    bench.add_argument("--seconds", type=float, default=20.0, help="simulated seconds")
    bench.add_argument("--json", action="store_true")
    bench.add_argument("--scenario", type=example_file(), default=None,
                       help="loop: the scenario, a file or a shipped name (default rthmt_regular)")
    bench.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                       help="loop: scenario overrides")
    bench.add_argument("--hold", type=float, default=0.0, metavar="SECONDS",
                       help="ads: hold the real-time twin with the bridge this long and report "
                            "its late cycles (target: <= 0.1 %% more than 0.5 ms late)")
    bench.add_argument("--loaded", action="store_true",
                       help="ads --hold: beside one busy process per core")
    bench.add_argument("--profile", action="store_true",
                       help="loop: also a run with the per-cycle cost table")
    bench.set_defaults(func=_cmd_bench)

    warm = sub.add_parser("warm", help="fill the on-disk caches (compiled PLCs, numba "
                          "kernels, filters, statics) of every shipped rig and scenario, so "
                          "that a run starts warm; an install's first run calls it")
    warm.add_argument("--quiet", action="store_true", help="only the summary line")
    warm.set_defaults(func=_cmd_warm)

    examples = sub.add_parser("examples", help="list the shipped scenarios, campaigns and "
                              "comparisons, or copy them (with their decks) into DIR to edit")
    examples.add_argument("dir", type=Path, nargs="?", default=None,
                          help="copy them here (an empty or new folder)")
    examples.set_defaults(func=_cmd_examples)

    rig = sub.add_parser("rig", help="rig packages (rigs/NAME): check one, or start your own")
    rig_sub = rig.add_subparsers(dest="rig_command", required=True)
    check = rig_sub.add_parser("check", help="load the model, compile the PLC, check the I/O "
                               "map and the link symbols, run 1 s with the drives off")
    check.add_argument("package", type=Path, help="the package's folder (holding rig.toml), "
                       "or a shipped package's name")
    check.set_defaults(func=_cmd_rig)
    new = rig_sub.add_parser("new", help="copy a rig package (its model, PLC and I/O map too) "
                             "as the start of your own")
    new.add_argument("name", help="the new package's folder")
    new.add_argument("--from", dest="from_rig", required=True,
                     help="a shipped package (dry, hull, 2dof) or a package folder")
    new.set_defaults(func=_cmd_rig)

    from . import fem as fem_cli  # noqa: PLC0415 (sub-commands register themselves)
    from . import plc as plc_cli  # noqa: PLC0415
    from . import study as study_cli  # noqa: PLC0415

    fem_cli.register(sub)
    plc_cli.register(sub)
    study_cli.register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        code = args.func(args)
        sys.stdout.flush()  # here, so that a closed pipe is caught below, not at exit
        return code
    except BrokenPipeError:
        # the reader went away (`rthmt ... | head`): end quietly, as a program killed by
        # SIGPIPE does for the shell (128 + 13); stdout pointed at /dev/null so that the
        # interpreter's own flush at exit does not raise again
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return EXIT_BROKEN_PIPE
    except RthmtError as exc:
        print(f"rthmt: error: {' '.join(str(exc).split())}", file=sys.stderr)
        return exc.exit_code  # 2 bad input, 7 a run failed (rthmt_mj.errors)
    except KeyboardInterrupt:
        print("rthmt: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED


if __name__ == "__main__":
    sys.exit(main())
