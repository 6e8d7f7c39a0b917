"""``rthmt plc run SOURCES... --cycles N``: run Structured Text standalone and print values;
``rthmt plc export SOURCES... --to DIR``: write them as a TwinCAT 3 PLC project."""
from __future__ import annotations

import json
import math
import re
from pathlib import Path

from ..errors import RthmtError

MAX_CYCLES = 100_000_000


def st_value(text: str):
    """A --set value as ST writes it: TRUE/FALSE, an integer (16#FF too), a number, 'text' or
    plain text (for a STRING)."""
    t = text.strip()
    if t.upper() in ("TRUE", "FALSE"):
        return t.upper() == "TRUE"
    m = re.fullmatch(r"(2|8|16)#([0-9A-Fa-f_]+)", t)
    if m:
        return int(m.group(2).replace("_", ""), int(m.group(1)))
    for conv in (int, float):
        try:
            return conv(t.replace("_", "")) if t else t
        except ValueError:
            pass
    if len(t) >= 2 and t[0] == t[-1] == "'":
        return t[1:-1]
    return t


def _check_literal(sym, value, text: str) -> None:
    """A --set value is an ST literal for its variable: TwinCAT's compiler refuses a literal
    out of its type's range, and an integer variable takes no fraction (the write would
    round it silently)."""
    from ..plc.checks import literal_error
    from ..plc.types import Elementary

    t = sym.type
    if not isinstance(t, Elementary) or isinstance(value, (bool, str)):
        return
    if (t.is_integer or t.kind == "time") and isinstance(value, float):
        raise RthmtError(f"'{sym.display}' is a {t.name}: cannot write {text} (not an integer)")
    why = literal_error(value, t, text)
    if why:
        raise RthmtError(why)


def _shown(value, name: str):
    """A watched value as JSON: elementary values as they are, arrays as lists."""
    if isinstance(value, (bool, int, str)):
        return value
    if isinstance(value, float):
        return value if math.isfinite(value) else str(value)
    if isinstance(value, list) and all(isinstance(v, (bool, int, float, str)) for v in value):
        return [_shown(v, name) for v in value]
    raise RthmtError(f"--watch {name}: a function block instance, a STRUCT, a pointer or an "
                     "array of them; watch its members or elements")


def _print_warnings(warnings) -> None:
    """TwinCAT's warnings on stderr, one a line (stdout stays the values, or the JSON)."""
    import sys

    for w in warnings:
        print(f"rthmt: {w}", file=sys.stderr)


def _run(args) -> int:
    from ..plc.runtime import PLC

    if not (math.isfinite(args.cycle_ms) and args.cycle_ms > 0):
        raise RthmtError(f"--cycle-ms must be a positive number, not {args.cycle_ms}")
    if not 0 <= args.cycles <= MAX_CYCLES:
        raise RthmtError(f"--cycles must be between 0 and {MAX_CYCLES}, not {args.cycles}")
    if args.watchdog_ms is not None and not (math.isfinite(args.watchdog_ms)
                                             and args.watchdog_ms > 0):
        raise RthmtError(f"--watchdog-ms must be a positive number, not {args.watchdog_ms}")
    try:
        plc = PLC.from_files(args.files, [args.program] if args.program else None,
                             cycle_s=args.cycle_ms / 1e3,
                             watchdog_s=None if args.watchdog_ms is None else args.watchdog_ms / 1e3,
                             fp_exceptions=args.fp_exceptions == "on", strict=args.strict)
    except RthmtError as exc:
        if args.program and str(exc).startswith("no PROGRAM named"):
            raise RthmtError(f"--program {args.program}: {exc}") from None
        raise
    _print_warnings(plc.warnings)
    watched = []
    for name in args.watch:  # unknown names fail first
        try:
            watched.append((name, plc.symbol(name)))
        except RthmtError as exc:
            raise RthmtError(f"--watch {name}: {exc}") from None
    for item in args.set:
        if "=" not in item:
            raise RthmtError(f"--set: expected VAR=VALUE, got '{item}'")
        name, text = item.split("=", 1)
        try:
            value = st_value(text)
            _check_literal(plc.symbol(name.strip()), value, text.strip())
            plc.write(name.strip(), value)
        except RthmtError as exc:
            raise RthmtError(f"--set {name.strip()}: {exc}") from None
    trace = None
    if args.trace:
        from ..plc.watch import watch_channels

        if not args.watch:
            raise RthmtError("--trace: name the variables to trace with --watch VAR")
        _, getters = watch_channels(plc, args.watch)
        trace = []
    for _ in range(args.cycles):
        plc.scan()
        if trace is not None:  # the scope: every watched variable after every scan
            trace.append((plc.cycles, *(get() for get in getters)))
        if plc.stopped:
            break
    if trace is not None:
        from ..plc.watch import write_trace

        write_trace(args.trace, args.watch, trace, args.cycle_ms / 1e3)
    values = {name: _shown(sym.get(), name) for name, sym in watched}
    result = {"cycles": plc.cycles, "values": values}
    if plc.stopped:
        result["stopped"] = True
        result["fault"] = str(plc.fault)
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print(f"cycles: {plc.cycles}")
        for name, value in values.items():
            print(f"{name} = {value}")
        if plc.stopped:
            print(f"PLC stopped: {plc.fault}")
    if plc.stopped:  # the one line on stderr, as for every error (rthmt_mj/cli.py)
        import sys

        print(f"rthmt: error: PLC stopped: {' '.join(str(plc.fault).split())}", file=sys.stderr)
    # a stopped PLC is a failed run: the project's 'failed' exit code where it has one (7 with
    # the exit-code table of issue 20), else 1
    from .. import errors as rthmt_errors
    return getattr(rthmt_errors, "EXIT_FAILED", 1) if plc.stopped else 0


def _export(args) -> int:
    from ..plc.twincat_xml import export_project

    files = list(args.files)
    programs, iomap = list(args.program) or None, None
    if args.rig is not None:  # a rig package's ST (and its concept's programs), by name or folder
        from pathlib import Path

        from ..loop.plc_setup import package_iomap
        from ..rig.package import find_package, load_package

        pkg = load_package(find_package(args.rig, Path.cwd(), "--rig", key="--rig"))
        if args.actuation is not None:  # a concept put on, as rig.actuation does
            from ..rig.concept_package import with_actuation

            pkg = with_actuation(pkg, args.actuation, key="--actuation")
        files += [pkg.plc_sources, *pkg.extra_sources]
        programs = programs or list(pkg.plc_tasks)  # every program the package's task runs
        iomap = package_iomap(pkg)
    elif args.io_map is not None:
        from ..plc.iomap import load_iomap

        iomap = load_iomap(args.io_map)
    if not files:
        raise RthmtError("plc export: name the ST sources (files or folders) or --rig PACKAGE")
    if not (math.isfinite(args.cycle_ms) and args.cycle_ms > 0):
        raise RthmtError(f"--cycle-ms must be a positive number, not {args.cycle_ms}")
    written = export_project(files, args.to, name=args.name, programs=programs,
                             cycle_s=args.cycle_ms / 1e3, iomap=iomap)
    for path in written:
        print(path)
    return 0


def register(sub) -> None:
    plc = sub.add_parser("plc", help="Structured Text PLC twin")
    psub = plc.add_subparsers(dest="plc_command", required=True)
    p = psub.add_parser("run", help="compile ST sources and run them for N cycles")
    p.add_argument("files", nargs="+", type=Path,
                   help=".st/.TcPOU/.TcGVL/.TcDUT files, a .plcproj or a folder")
    p.add_argument("--cycles", type=int, required=True)
    p.add_argument("--cycle-ms", type=float, default=1.0)
    p.add_argument("--watchdog-ms", type=float, default=None,
                   help="the scan's wall-time budget (default: 10 cycles, at least 10 ms)")
    p.add_argument("--program", default=None, help="PROGRAM to run (default: the first)")
    p.add_argument("--fp-exceptions", choices=("on", "off"), default="on",
                   help="TwinCAT's task option Floating Point Exceptions: on (TwinCAT's "
                        "default) stops the PLC at a divide-by-zero or invalid operation, off "
                        "gives IEEE NaN/inf")
    p.add_argument("--strict", action="store_true",
                   help="TwinCAT's warnings (static analysis SA0102, SA0052, SA0131, SA0132; "
                        "C0543) are errors")
    p.add_argument("--set", action="append", default=[], metavar="VAR=VALUE")
    p.add_argument("--watch", action="append", default=[], metavar="VAR")
    p.add_argument("--trace", type=Path, default=None, metavar="FILE",
                   help="write every --watch variable after every cycle to FILE "
                        "(CSV; Parquet for a .parquet name)")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=_run)
    e = psub.add_parser("export", help="write ST sources as a TwinCAT 3 PLC project "
                        "(.TcPOU, .TcGVL, .TcDUT and a .plcproj)")
    e.add_argument("files", nargs="*", type=Path,
                   help=".st files or folders (or --rig instead)")
    e.add_argument("--rig", default=None, metavar="PACKAGE",
                   help="export a rig package's PLC: a shipped name (dry, 2dof, force...) or "
                        "a package folder")
    e.add_argument("--actuation", default=None, metavar="CONCEPT",
                   help="with --rig: the actuation concept put on (force, cable), as the "
                        "scenario key rig.actuation")
    e.add_argument("--to", type=Path, required=True, help="folder to write the project into")
    e.add_argument("--name", default="RigPLC", help="the PLC project's name")
    e.add_argument("--program", action="append", default=[], metavar="PROGRAM",
                   help="a PROGRAM the task calls, in order (repeat it; default: the rig "
                        "package's [plc] tasks with --rig, else MAIN)")
    e.add_argument("--cycle-ms", type=float, default=1.0, help="the task's cycle time")
    e.add_argument("--io-map", type=Path, default=None, metavar="TOML",
                   help="an I/O map to export as NAME_io_links.csv (--rig: the package's)")
    e.set_defaults(func=_export)
