"""``rthmt plc run FILE... --cycles N``: run Structured Text standalone and print values."""
from __future__ import annotations

import json
from pathlib import Path

from ..config import parse_value
from ..errors import RthmtError


def _run(args) -> int:
    from .runtime import PLC

    plc = PLC.from_files(args.files, [args.program] if args.program else None,
                         cycle_s=args.cycle_ms / 1e3)
    for item in args.set:
        if "=" not in item:
            raise RthmtError(f"--set: expected VAR=VALUE, got {item!r}")
        name, text = item.split("=", 1)
        plc.write(name.strip(), parse_value(text.strip()))
    trace = None
    if args.trace:
        from ..record.watch import watch_channels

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
        from ..record.watch import write_trace

        write_trace(args.trace, args.watch, trace, args.cycle_ms / 1e3)
    values = {name: plc.read(name) for name in args.watch}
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
    return 1 if plc.stopped else 0


def register(sub) -> None:
    plc = sub.add_parser("plc", help="Structured Text PLC twin")
    psub = plc.add_subparsers(dest="plc_command", required=True)
    p = psub.add_parser("run", help="compile ST files and run them for N cycles")
    p.add_argument("files", nargs="+", type=Path)
    p.add_argument("--cycles", type=int, required=True)
    p.add_argument("--cycle-ms", type=float, default=1.0)
    p.add_argument("--program", default=None, help="PROGRAM to run (default: the first)")
    p.add_argument("--set", action="append", default=[], metavar="VAR=VALUE")
    p.add_argument("--watch", action="append", default=[], metavar="VAR")
    p.add_argument("--trace", type=Path, default=None, metavar="FILE",
                   help="write every --watch variable after every cycle to FILE "
                        "(CSV; Parquet for a .parquet name)")
    p.add_argument("--json", action="store_true")
    p.set_defaults(func=_run)
