"""Compile Structured Text into Python, once: one class per PROGRAM and FUNCTION_BLOCK,
one function per FUNCTION. A scan then runs plain Python, with no tree walking.

Semantics follow IEC 61131-3 as TwinCAT implements them: identifiers are case-insensitive;
integer results wrap to the width of the variable they are stored in (intermediate results are
computed wide, as TwinCAT does in 32/64-bit registers); REAL variables hold IEEE singles;
integer '/' truncates towards zero and MOD keeps the dividend's sign; division by zero and array
bound violations are PLC exceptions.

The stages live in their own modules: frontend (parse), declarations, scope/expressions/
statements (code), checks (TwinCAT's compile errors), codegen, cache (on disk).
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

from . import stdlib
from .errors import PLCCompileError
from .model import POU, ArrayT, FBT, Var  # noqa: F401 (re-exported)

@dataclass
class CompiledProject:
    namespace: dict
    source: str
    origin: list
    compiler: object  # declarations.Compiler, or its stripped copy from the cache

    def program(self, name: str):
        return self.namespace[f"P_{name.lower()}"]

    @property
    def globals(self):
        return self.namespace["G"]

    def locate(self, tb) -> tuple[str | None, int | None]:
        """ST file and line of the innermost generated frame in a traceback."""
        found = (None, None)
        while tb is not None:
            if tb.tb_frame.f_code.co_filename == "<plc>":
                index = tb.tb_lineno - 1
                if 0 <= index < len(self.origin) and self.origin[index][0]:
                    found = self.origin[index]
            tb = tb.tb_next
        return found


_CACHE: dict = {}


def compile_files(paths, fp_exceptions: bool = True) -> CompiledProject:
    """Parse and compile once per set of sources: in memory by path, size and mtime; on disk
    (plc/cache.py) by content and the compiler's version. Every call gets fresh PLC state:
    the generated module is executed anew. ``fp_exceptions``: the task's Floating Point
    Exceptions option (rthmt_mj/plc/stdlib.py runtime; TwinCAT's default is on)."""
    from . import cache
    from .frontend import check_readable

    paths = [Path(p) for p in paths]
    for p in paths:
        check_readable(p)
    key = tuple((str(p.resolve()), p.stat().st_size, p.stat().st_mtime_ns) for p in paths)
    cached = _CACHE.get(key)
    if cached is None:
        disk_key = cache.source_key(paths)
        entry = cache.load(disk_key, paths)
        if entry is not None:
            cached = (entry["compiler"], entry["source"], entry["origin"], entry["code"])
        else:
            compiler, source, origin, code = _compile(paths)
            cache.store(disk_key, source, origin, code, compiler, paths)
            cached = (compiler, source, origin, code)
        _CACHE[key] = cached
    compiler, source, origin, code = cached
    namespace = {"STD": stdlib.runtime(fp_exceptions), "math": math}
    exec(code, namespace)
    return CompiledProject(namespace, source, origin, compiler)


def _compile(paths):
    from .codegen import CodeGen
    from .declarations import Compiler

    from .expressions import _WRAPPED

    _WRAPPED.clear()
    compiler = Compiler()
    compiler.add_files(paths)
    source, origin = CodeGen(compiler).generate()
    try:
        code = compile(source, "<plc>", "exec")
    except SyntaxError as exc:  # a fault of ours, not of the ST
        file, line = origin[exc.lineno - 1] if exc.lineno and exc.lineno <= len(origin) else (None, None)
        raise PLCCompileError(f"internal compiler error: {exc.msg}", file, line) from None
    except (RecursionError, MemoryError):
        raise PLCCompileError("the program is too deeply nested for the twin") from None
    return compiler, source, origin, code
