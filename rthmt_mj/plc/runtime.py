"""The PLC runtime: tasks, the process image, symbol access by name, PLC exceptions.

    plc = PLC.from_files(paths, iomap=load_iomap(...), cycle_s=0.001)
    plc.write_inputs({"wStatusWord1": 8, ...})   # the %I* image, by twin signal name
    plc.scan()                                   # one task cycle
    plc.outputs                                  # the %Q* image, by twin signal name
    plc.read("MAIN.DoubleFromJava"); plc.write("ReadSurgePos.PULLOUT", True)

A PLC exception (division by zero, array bound violation) stops the PLC as TwinCAT does:
``stopped`` is set, ``fault`` names the ST file and line, the outputs take their safe values
(drives off) and further scans do nothing until ``reset()``.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass
from pathlib import Path
from time import perf_counter

from . import stdlib
from .compiler import ArrayT, CompiledProject, FBT, compile_files
from .errors import PLCCompileError, PLCRuntimeError, PlcFault
from .iomap import IOMap
from .types import ELEMENTARY, Elementary, coerce, default_value

# Cycle watchdog: a scan may run WATCHDOG_CYCLES task cycles of wall time (at least
# MIN_WATCHDOG_S, so that a loaded machine's scheduler pauses do not stop a PLC whose loops
# are short) before it is aborted and the PLC stops. Only loops are checked: straight-line
# code always ends. TwinCAT counts an exceeded cycle and goes on; the twin stops, as the issue
# asks, because a scan that runs away here blocks the whole simulation.
WATCHDOG_CYCLES = 10
MIN_WATCHDOG_S = 0.01


@dataclass
class Symbol:
    owner: object
    attr: str
    type: object
    display: str
    index: int | None = None  # array element
    location: str | None = None  # '%I*', '%Q*' or None
    path: list | None = None  # deeper symbols: ('a', attr) / ('i', index) steps from owner

    def _parent(self):
        obj = self.owner
        for kind, key in self.path[:-1]:
            obj = getattr(obj, key) if kind == "a" else obj[key]
        return obj

    def get(self):
        if self.path is not None:
            kind, key = self.path[-1]
            parent = self._parent()
            return getattr(parent, key) if kind == "a" else parent[key]
        value = getattr(self.owner, self.attr)
        return value if self.index is None else value[self.index]

    def set(self, value) -> None:
        """Write a value from outside the PLC (ADS, --set, the twin): of the variable's kind
        (BOOL: a bool; numbers: int or float, finite for integers; STRING: str), else an
        error naming the symbol; whole arrays and function block instances are refused."""
        t = self.type
        if not isinstance(t, Elementary):
            raise PLCCompileError(f"'{self.display}' is {'an array' if isinstance(t, ArrayT) else 'a function block instance'}"
                                  "; write its elements or members one by one")
        ok = {"bool": lambda v: isinstance(v, bool) or type(v).__name__ == "bool_",
              "string": lambda v: isinstance(v, str)}.get(
            t.kind, lambda v: isinstance(v, (int, float)) and not isinstance(v, bool)
            and (t.is_real or math.isfinite(v)))
        if not ok(value):
            if t.kind in ("int", "bits", "time") and hasattr(value, "__int__") and \
                    not isinstance(value, (bool, str)):  # numpy integers and floats
                value = float(value) if not float(value).is_integer() else int(value)
                if not ok(value):
                    raise PLCCompileError(f"'{self.display}' is a {t.name}: cannot write "
                                          f"{value!r}")
            elif t.is_real and hasattr(value, "__float__") and not isinstance(value, (bool, str)):
                value = float(value)
            else:
                raise PLCCompileError(f"'{self.display}' is a {t.name}: cannot write {value!r}")
        self._store(coerce(value, t))

    def _store(self, value) -> None:
        if self.path is not None:
            kind, key = self.path[-1]
            parent = self._parent()
            if kind == "a":
                setattr(parent, key, value)
            else:
                parent[key] = value
            return
        if self.index is None:
            setattr(self.owner, self.attr, value)
        else:
            getattr(self.owner, self.attr)[self.index] = value


def _parse_symbol(name: str) -> list:
    """'prog.axes[2].pos' -> [('a', 'prog'), ('a', 'axes'), ('i', 2), ('a', 'pos')]."""
    steps, pos, text = [], 0, name.strip()
    token = re.compile(r"\s*(?:\.?\s*([A-Za-z_]\w*)|\[([^\]]*)\])")
    while pos < len(text):
        m = token.match(text, pos)
        if m is None or (m.group(1) and steps and not text[pos:m.end()].lstrip().startswith(".")
                         and steps[-1][0] == "a"):
            raise PLCCompileError(f"'{name}' is not a symbol name (PROGRAM.var, LIST.var, "
                                  "inst.member, arr[3])")
        if m.group(1):
            steps.append(("a", m.group(1)))
        else:
            if not steps:
                raise PLCCompileError(f"'{name}' is not a symbol name")
            for part in m.group(2).split(","):
                try:
                    steps.append(("i", int(part.strip())))
                except ValueError:
                    raise PLCCompileError(f"'{name}': the index must be an integer") from None
        pos = m.end()
    if not steps or steps[0][0] != "a":
        raise PLCCompileError(f"'{name}' is not a symbol name (PROGRAM.var, LIST.var, "
                              "inst.member, arr[3])")
    return steps


def _converter(typ) -> str:
    """Python expression (of ``v``) converting a twin value to what a variable of ``typ``
    holds: BOOL bool, LREAL float, REAL rounded to single, integers wrapped to their width."""
    if isinstance(typ, Elementary):
        if typ.kind == "bool":
            return "bool(v)"
        if typ.kind == "real":
            return "to_real32(v)" if typ.bits == 32 else "float(v)"
        if typ.is_integer:
            mask = (1 << typ.bits) - 1
            if typ.signed:
                half = 1 << (typ.bits - 1)
                return f"((int(v) + {half}) & {mask}) - {half}"
            return f"int(v) & {mask}"
    return "v"


def _image_copiers(inputs, outputs):
    """The process image's copies as two generated functions (the I/O map is fixed when the
    PLC is made): ``copy_in(values)`` sets each mapped input present in ``values``, converted
    as ``_converter`` does, and ``copy_out(out)`` reads every mapped output into ``out``.
    The same assignments as a loop over the map, without its per-signal lookups."""
    from .types import to_real32

    env = {"to_real32": to_real32}
    rows = ["def copy_in(values):"]
    for i, (owner, attr, sig, conv) in enumerate(inputs):
        env[f"o{i}"] = owner
        rows += [f"    if {sig!r} in values:",
                 f"        v = values[{sig!r}]",
                 f"        o{i}.{attr} = {conv}"]
    rows.append("    return None")
    rows.append("def copy_out(out):")
    for i, (sym, sig) in enumerate(outputs):
        if sym.path is None and sym.index is None and sym.attr.isidentifier():
            env[f"q{i}"] = sym.owner
            rows.append(f"    out[{sig!r}] = q{i}.{sym.attr}")
        else:
            env[f"g{i}"] = sym.get
            rows.append(f"    out[{sig!r}] = g{i}()")
    rows.append("    return None")
    exec(compile("\n".join(rows), "<plc process image>", "exec"), env)  # noqa: S102
    return env["copy_in"], env["copy_out"]


def check_strict(warnings) -> None:
    """--strict: the first of TwinCAT's warnings as the error (all of them listed after it)."""
    if warnings:
        err = warnings[0].as_error()
        if len(warnings) > 1:
            err.args = (str(err) + "\n" + "\n".join(str(w) for w in warnings[1:]),)
        raise err


class PLC:
    engine = "interpreted"  # the reference; plc/flat_runtime.CompiledPLC: "compiled"

    def __init__(self, project: CompiledProject, task_programs: list[str] | None = None,
                 cycle_s: float = 0.001, iomap: IOMap | None = None,
                 watchdog_s: float | None = None):
        self.project = project
        # TwinCAT's warnings for these sources (static analysis, C0543), in source order
        self.warnings = list(getattr(project.compiler, "warnings", ()))
        comp = project.compiler
        programs = [n for n, p in comp.pous.items() if p.kind == "program"]
        if not programs:
            raise PLCCompileError("no PROGRAM in the sources")
        if task_programs is None:
            task_programs = [programs[0]]
        self.task = []
        for name in task_programs:
            key = name.lower()
            if key not in programs:
                raise PLCCompileError(f"no PROGRAM named '{name}' (have: "
                                      f"{', '.join(comp.pous[p].display for p in programs)})")
            self.task.append(project.program(key))
        self.task_names = [n.lower() for n in task_programs]
        if not (isinstance(cycle_s, (int, float)) and math.isfinite(cycle_s) and cycle_s > 0):
            raise PLCCompileError(f"the cycle time must be a positive number of seconds, not "
                                  f"{cycle_s}")
        self.cycle_s = cycle_s
        self.cycle_ms = cycle_s * 1e3
        # the scan's wall-time budget (TwinCAT's exceed counter); default a few cycles
        wd_s = WATCHDOG_CYCLES * cycle_s if watchdog_s is None else watchdog_s
        if not (isinstance(wd_s, (int, float)) and wd_s > 0 and not math.isnan(wd_s)):
            raise PLCCompileError(f"the cycle watchdog must be a positive time, not {wd_s}")
        self.watchdog_s = max(float(wd_s), MIN_WATCHDOG_S)
        self.cycles = 0
        self.stopped = False
        self.fault: PLCRuntimeError | None = None
        self.iomap = iomap or IOMap()
        self._in = [(self.symbol(sym), sig) for sym, sig in self.iomap.inputs.items()]
        self._out = [(self.symbol(sym), sig) for sym, sig in self.iomap.outputs.items()]
        self._check_locations()
        # inputs are copied every scan: bind owner, attribute and conversion once
        self._in_fast = []
        for sym, sig in self._in:
            if sym.index is not None or sym.path is not None:
                raise PLCCompileError(f"'{sym.display}': array elements cannot be mapped",
                                      self.iomap.source)
            self._in_fast.append((sym.owner, sym.attr, sig, _converter(sym.type)))
        self.inputs: dict[str, object] = {}
        self.outputs: dict[str, object] = {sig: sym.get() for sym, sig in self._out}
        self._copy_in, self._copy_out = _image_copiers(self._in_fast, self._out)
        self._clock_ms = 0.0

    @classmethod
    def from_files(cls, paths, programs: list[str] | None = None, cycle_s: float = 0.001,
                   iomap: IOMap | None = None, watchdog_s: float | None = None,
                   fp_exceptions: bool = True, strict: bool = False) -> "PLC":
        """``paths``: .st, .TcPOU, .TcGVL, .TcDUT files, a .plcproj or a folder of them;
        ``fp_exceptions``: TwinCAT's task option (on: a divide-by-zero or invalid operation
        stops the PLC with file:line; off: IEEE NaN/inf), on by default as TwinCAT's;
        ``strict``: TwinCAT's warnings (``PLC.warnings``: static analysis SA0102, SA0052,
        SA0131/SA0132, C0543) are errors."""
        from .project import expand_sources

        sources = expand_sources(paths)
        project = compile_files(sources, fp_exceptions)
        if strict:
            check_strict(project.compiler.warnings)
        if not any(p.kind == "program" for p in project.compiler.pous.values()):
            names = ", ".join(Path(s).name for s in sources)
            raise PLCCompileError(f"no PROGRAM in the sources ({names})")
        return cls(project, programs, cycle_s, iomap, watchdog_s)

    def _check_locations(self) -> None:
        """Inputs must be AT %I* (or unlocated) variables, outputs AT %Q*."""
        for sym, _ in self._in:
            if sym.location == "%Q*":
                raise PLCCompileError(f"'{sym.display}' is an output (%Q*) but mapped as an "
                                      "input", self.iomap.source)
        for sym, _ in self._out:
            if sym.location == "%I*":
                raise PLCCompileError(f"'{sym.display}' is an input (%I*) but mapped as an "
                                      "output", self.iomap.source)

    # ------------------------------------------------------------------ symbols
    def symbol(self, name: str) -> Symbol:
        """'MAIN.x', 'GVL.x', 'x' (a global, or a variable of the task's first program),
        'prog.inst.member', 'prog.arr[3]', 'prog.axes[2].pos', 'prog.m[1, 2]'."""
        comp = self.project.compiler
        steps = _parse_symbol(name)
        head = steps[0][1].lower()
        rest = steps[1:]
        if head in comp.pous and comp.pous[head].kind == "program" and rest and \
                rest[0][0] == "a":
            owner, vars_ = self.project.program(head), comp.pous[head].vars
        elif (head in comp.gvls or head == "gvl") and rest and rest[0][0] == "a":
            owner = self.project.globals
            names = comp.gvls.get(head, comp.globals)
            vars_ = {k: v for k, v in comp.globals.items() if k in names}
        else:  # unqualified: a global, or a variable of the task's first program
            first = comp.pous[self.task_names[0]]
            if head in comp.globals:
                owner, vars_ = self.project.globals, comp.globals
            elif head in first.vars:
                owner, vars_ = self.project.program(first.name), first.vars
            else:
                raise PLCCompileError(f"unknown symbol '{name}'")
            rest = steps
        # walk: the first step names a variable of owner
        key = rest[0][1].lower()
        var = vars_.get(key)
        if var is None:
            raise PLCCompileError(f"unknown symbol '{name}'")
        path = [("a", f"v_{key}")]
        typ, location = var.type, var.location
        for kind, value in rest[1:]:
            if kind == "i":
                if not isinstance(typ, ArrayT):
                    raise PLCCompileError(f"'{name}' is not an array")
                if not typ.lo <= value <= typ.hi:
                    raise PLCCompileError(f"'{name}': index outside [{typ.lo}..{typ.hi}]")
                path.append(("i", value - typ.lo))
                typ = typ.elem
                continue
            key = value.lower()
            if not isinstance(typ, FBT):
                raise PLCCompileError(f"'{name}': '{value}' selected from a value that has no "
                                      "members")
            std = stdlib.STANDARD_FBS.get(typ.name.upper())
            if std is not None:
                if key not in std.TYPES:
                    raise PLCCompileError(f"unknown symbol '{name}'")
                typ = ELEMENTARY[std.TYPES[key]]
            else:
                member = comp.pous[typ.name].vars.get(key)
                if member is None:
                    raise PLCCompileError(f"unknown symbol '{name}'")
                typ = member.type
            path.append(("a", f"v_{key}"))
            location = None
        sym = Symbol(owner, path[-1][1], typ, name, location=location)
        if len(path) == 1:
            return sym
        if len(path) == 2 and path[1][0] == "i":  # an array element: the common fast form
            sym.attr, sym.index = path[0][1], path[1][1]
            return sym
        sym.path = path
        return sym

    def read(self, name: str):
        return self.symbol(name).get()

    def write(self, name: str, value) -> None:
        self.symbol(name).set(value)

    # ------------------------------------------------------------------ cycle
    def write_inputs(self, values: dict) -> None:
        self.inputs.update(values)

    def scan(self) -> dict:
        """One task cycle: inputs -> programs -> outputs. Returns the output image."""
        if self.stopped:
            return self.outputs
        self._copy_in(self.inputs)
        self._clock_ms += self.cycle_ms
        stdlib.CLOCK.now_ms = int(round(self._clock_ms))
        wd = stdlib.WATCHDOG
        wd.budget_s = self.watchdog_s
        wd.deadline = perf_counter() + self.watchdog_s
        try:
            for prog in self.task:
                prog.run()
        except PLCRuntimeError as exc:
            self._stop(exc, exc.__traceback__)
            return self.outputs
        except RecursionError as exc:
            self._stop(PlcFault("stack overflow (recursion)"), exc.__traceback__)
            return self.outputs
        except MemoryError as exc:
            self._stop(PlcFault("out of memory"), exc.__traceback__)
            return self.outputs
        except Exception as exc:  # noqa: BLE001 - any fault inside a scan stops the PLC safely
            self._stop(PlcFault(f"internal error in the scan ({type(exc).__name__}: {exc})"),
                       exc.__traceback__)
            return self.outputs
        out = self.outputs
        self._copy_out(out)
        self.cycles += 1
        return out

    def _stop(self, exc: PLCRuntimeError, tb) -> None:
        """Stop as TwinCAT does on a PLC exception, with the outputs safe: every mapped output
        takes its [safe] value of the I/O map (default 0: control words 0 = drives off, set
        points 0) and every AT %Q* variable in the PLC's memory is zeroed, so nothing that
        reads the PLC after the stop sees a live command."""
        file, line = self.project.locate(tb)
        self._halt(exc.locate(file, line))

    def _halt(self, fault: PLCRuntimeError) -> None:
        self.fault = fault
        self.stopped = True
        for _sym, sig in self._out:
            self.outputs[sig] = self.iomap.safe.get(sig, 0)
        for sym in self._located_outputs():
            try:
                sym.set(default_value(sym.type))
            except Exception:  # noqa: BLE001 - a fault is being handled; keep the first one
                pass

    def _located_outputs(self):
        comp = self.project.compiler
        for name, pou in comp.pous.items():
            if pou.kind != "program":
                continue
            for var in pou.vars.values():
                if var.location and var.location.upper().startswith("%Q") and \
                        isinstance(var.type, Elementary):
                    yield Symbol(self.project.program(name), f"v_{var.name}", var.type,
                                 f"{pou.display}.{var.display}")
        for key, var in comp.globals.items():
            if var.location and var.location.upper().startswith("%Q") and \
                    isinstance(var.type, Elementary):
                yield Symbol(self.project.globals, f"v_{key}", var.type, var.display)

    def reset(self) -> None:
        self.stopped = False
        self.fault = None
