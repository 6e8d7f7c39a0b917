"""The compiled PLC path: the interpreter's generated module (plc/codegen.py) translated to
numba functions over a FLAT process image.

Every scalar variable of every program, global list and function block instance (the
standard blocks' hidden state too) gets one slot in two arrays: ``F`` (float64: REAL, LREAL)
and ``I`` (int64: BOOL, the integer kinds, TIME). A block instance is a base offset pair
(bf, bi) into them, an array of scalars or of instances a run of slots with a stride. Each
block's body becomes ``run_<class>(F, I, bf, bi, now)`` (``now``: the PLC clock in ms, what
the timers read), the task ``scan(F, I, now)``; plain ``@njit(cache=True)`` functions in a
generated file kept on disk beside the PLC cache, so numba's own cache finds them again.

The translation reads the interpreter's generated Python, not the ST: the wrap-around of
integers, the REAL rounding and the PLC exceptions are the same expressions the interpreter
runs, on int64/float64 instead of Python int/float (plc/flat_std.py: why the values agree).
It is a white list: any construct it does not know (a loop, a string, a pointer or reference,
a FUNCTION or METHOD call, a 64-bit integer, a struct copy) is refused with
PLCCompileError naming the ST file:line, never translated approximately.
"""
from __future__ import annotations

import ast
import hashlib
import importlib.util
import inspect
import math
import os
import re
import sys
import textwrap
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import stdlib  # the standard blocks (stdfbs.py) as stdlib re-exports them
from .errors import PLCCompileError

FORMAT = 1  # bump when the generated file's shape changes
_INT64 = 1 << 63


# ---------------------------------------------------------------- layout
@dataclass
class ClassLayout:
    name: str
    fields: dict = field(default_factory=dict)  # attr -> Field tuple
    nf: int = 0
    ni: int = 0


@dataclass
class ListLayout:
    n: int
    elem: object  # "F", "I", ClassLayout or ListLayout
    sf: int  # stride in F
    si: int  # stride in I


def _slots(cls) -> list[str]:
    names = []
    for klass in reversed(cls.__mro__):
        for n in getattr(klass, "__slots__", ()):
            if n not in names:
                names.append(n)
    return names


def _scalar_kind(value):
    if isinstance(value, bool) or (isinstance(value, int) and not isinstance(value, bool)):
        return "I"
    if isinstance(value, float):
        return "F"
    return None


class Layout:
    """The flat image of a project's objects (the interpreter's namespace, fresh)."""

    def __init__(self, namespace: dict):
        self.classes: dict[type, ClassLayout] = {}
        self.roots: dict[str, tuple] = {}  # 'G' / 'P_main' -> (ClassLayout, bf, bi)
        # (id(container), attr or index) -> ("F"|"I", i); the namespace keeps the containers
        self.slots: dict[tuple, tuple] = {}
        self._target = (None, None)
        nf = ni = 0
        roots = ["G"] + sorted(k for k in namespace if k.startswith("P_"))
        for name in roots:
            obj = namespace[name]
            lay = self.of(obj)
            self.roots[name] = (lay, nf, ni)
            nf += lay.nf
            ni += lay.ni
        self.F = np.zeros(max(nf, 1))
        self.I = np.zeros(max(ni, 1), dtype=np.int64)
        self.namespace = namespace
        self.capture(self.F, self.I)

    def capture(self, floats, ints) -> None:
        """The namespace's objects' present values into the arrays ``floats`` (F) and
        ``ints`` (I) (at build: the initial image; the equality tests: the interpreter's
        state after each scan)."""
        self._target = (floats, ints)
        for name, (lay, bf, bi) in self.roots.items():
            self._fill(self.namespace[name], lay, bf, bi)

    def of(self, obj) -> ClassLayout:
        cls = type(obj)
        lay = self.classes.get(cls)
        if lay is not None:
            return lay
        lay = ClassLayout(cls.__name__)
        self.classes[cls] = lay
        for attr in _slots(cls):
            value = getattr(obj, attr, None)
            kind = _scalar_kind(value)
            if kind == "F":
                lay.fields[attr] = ("F", lay.nf)
                lay.nf += 1
            elif kind == "I":
                lay.fields[attr] = ("I", lay.ni)
                lay.ni += 1
            elif isinstance(value, list):
                sub = self._list(value)
                if sub is None:
                    lay.fields[attr] = ("none", "an array of a kind the compiled path does not hold")
                    continue
                lay.fields[attr] = ("list", sub, lay.nf, lay.ni)
                lay.nf += sub.n * sub.sf
                lay.ni += sub.n * sub.si
            elif hasattr(type(value), "__slots__") and not isinstance(value, (str, bytes)):
                sub = self.of(value)
                lay.fields[attr] = ("inst", sub, lay.nf, lay.ni)
                lay.nf += sub.nf
                lay.ni += sub.ni
            else:
                lay.fields[attr] = ("none", f"a {type(value).__name__} (a STRING, pointer or "
                                    "reference), which the compiled path does not hold")
        return lay

    def _list(self, value: list):
        if not value:
            return None
        first = value[0]
        kind = _scalar_kind(first)
        if kind is not None:
            if any(_scalar_kind(v) != kind for v in value):
                return None
            return ListLayout(len(value), kind, int(kind == "F"), int(kind == "I"))
        if isinstance(first, list):
            subs = [self._list(v) for v in value]
            if subs[0] is None or any(s != subs[0] for s in subs):
                return None
            s = subs[0]
            return ListLayout(len(value), s, s.n * s.sf, s.n * s.si)
        if hasattr(type(first), "__slots__") and all(type(v) is type(first) for v in value):
            lay = self.of(first)
            return ListLayout(len(value), lay, lay.nf, lay.ni)
        return None

    def _fill(self, obj, lay: ClassLayout, bf: int, bi: int) -> None:
        for attr, f in lay.fields.items():
            value = getattr(obj, attr, None)
            if f[0] in ("F", "I"):
                i = (bf if f[0] == "F" else bi) + f[1]
                self.slots[(id(obj), attr)] = (f[0], i)
                self._target[f[0] == "I"][i] = value
            elif f[0] == "inst":
                self._fill(value, f[1], bf + f[2], bi + f[3])
            elif f[0] == "list":
                self._fill_list(value, f[1], bf + f[2], bi + f[3])

    def _fill_list(self, value: list, lay: ListLayout, bf: int, bi: int) -> None:
        for k, v in enumerate(value):
            ef, ei = bf + k * lay.sf, bi + k * lay.si
            if lay.elem in ("F", "I"):
                i = ef if lay.elem == "F" else ei
                self.slots[(id(value), k)] = (lay.elem, i)
                self._target[lay.elem == "I"][i] = v
            elif isinstance(lay.elem, ClassLayout):
                self._fill(v, lay.elem, ef, ei)
            else:
                self._fill_list(v, lay.elem, ef, ei)


# ---------------------------------------------------------------- translation
_BINOPS = {ast.Add: "+", ast.Sub: "-", ast.Mult: "*", ast.Div: "/", ast.FloorDiv: "//",
           ast.Mod: "%", ast.LShift: "<<", ast.RShift: ">>", ast.BitOr: "|",
           ast.BitXor: "^", ast.BitAnd: "&"}
_CMPOPS = {ast.Eq: "==", ast.NotEq: "!=", ast.Lt: "<", ast.LtE: "<=", ast.Gt: ">",
           ast.GtE: ">="}
_UNOPS = {ast.Not: "not ", ast.USub: "-", ast.UAdd: "+", ast.Invert: "~"}
_BUILTINS = {"float", "int", "abs", "bool", "min", "max"}
_MATH = {"floor", "ceil", "fabs", "isnan", "isinf", "isfinite", "copysign", "inf", "nan",
         "pi", "e"}
# STD name -> (flat_std name | (strict, ieee), takes a site)
_STD = {"fdiv": (("fdiv", "fdiv_ieee"), True), "idiv": ("idiv", True),
        "imod": ("imod", True), "ROUND": ("ROUND", True), "trunc": ("trunc", True),
        "REAL32": ("REAL32", False), "limit": ("limit", False), "sel": ("sel", False),
        "sqrt": (("sqrt_strict", "sqrt_ieee"), True), "ln": (("ln_strict", "ln_ieee"), True),
        "log": (("log_strict", "log_ieee"), True), "log10": (("log_strict", "log_ieee"), True),
        "asin": (("asin_strict", "asin_ieee"), True),
        "acos": (("acos_strict", "acos_ieee"), True),
        "expt": (("expt_strict", "expt_ieee"), True), "exp": ("exp", True),
        "atan": ("atan", True), "atan2": ("atan2", True)}
_TRIG = {"sin": 0, "cos": 1, "tan": 2}
_STD_REFUSED = {
    "AttrRef": "a POINTER or REFERENCE (ADR, REF=, an interface or VAR_IN_OUT binding)",
    "ItemRef": "a POINTER or REFERENCE (ADR, REF=, an interface or VAR_IN_OUT binding)",
    "clone": "a whole STRUCT, array or block instance assigned (a memory copy)",
    "mux": "MUX (a variable number of operands)",
    "string_to": "a STRING conversion", "to_string": "a STRING conversion"}
_SHIFTS = {"shl", "shr", "rol", "ror"}


class Refused(Exception):
    """A construct the compiled path does not take (with the generated line it is on)."""

    def __init__(self, what: str, node=None):
        super().__init__(what)
        self.what = what
        self.lineno = getattr(node, "lineno", None)


def _off(base: str, const: int) -> str:
    if not base:
        return str(const)
    return base if const == 0 else f"{base} + {const}"


class _Fn:
    """One block body (a ``run`` method) as the lines of a numba function."""

    def __init__(self, tr: "Translator", lay: ClassLayout | None, std: bool):
        self.tr = tr
        self.lay = lay
        self.std = std  # a standard block of stdfbs.py (no sites: it raises nothing)
        self.rows: list[str] = []
        self.locals: set[str] = set()
        self.aliases: dict[str, tuple] = {}
        self.tmp = 0

    # references: ("inst", layout, (fbase, fconst), (ibase, iconst)) | ("list", ...) |
    # ("F"|"I", index-expression) | ("local", name)
    def ref(self, node):
        if isinstance(node, ast.Name):
            if node.id == "self" and self.lay is not None:
                return ("inst", self.lay, ("bf", 0), ("bi", 0))
            if node.id in self.aliases:
                return self.aliases[node.id]
            if node.id in self.tr.layout.roots:
                lay, bf, bi = self.tr.layout.roots[node.id]
                return ("inst", lay, ("", bf), ("", bi))
            if node.id in self.locals:
                return ("local", f"l_{node.id}")
            raise Refused(f"the name '{node.id}'", node)
        if isinstance(node, ast.Attribute):
            if isinstance(node.value, ast.Name) and node.value.id == "CLOCK" and \
                    node.attr == "now_ms":
                return ("local", "now")
            base = self.ref(node.value)
            if base[0] != "inst":
                raise Refused(f"'.{node.attr}' of something that is not a block instance", node)
            f = base[1].fields.get(node.attr)
            if f is None:
                raise Refused(f"the member '{node.attr}' of {base[1].name}", node)
            (fb, fc), (ib, ic) = base[2], base[3]
            if f[0] == "F":
                return ("F", _off(fb, fc + f[1]))
            if f[0] == "I":
                return ("I", _off(ib, ic + f[1]))
            if f[0] == "none":
                raise Refused(f"'{node.attr[2:]}': {f[1]}", node)
            return (f[0], f[1], (fb, fc + f[2]), (ib, ic + f[3]))
        if isinstance(node, ast.Subscript):
            if isinstance(node.slice, ast.Slice):
                raise Refused("a STRING (its length cut to the declared size)", node)
            base = self.ref(node.value)
            if base[0] != "list":
                raise Refused("an index into something that is not an array", node)
            lay, (fb, fc), (ib, ic) = base[1], base[2], base[3]
            k = self.expr(node.slice)
            fb2 = _join(fb, f"({k}) * {lay.sf}" if lay.sf != 1 else f"({k})") if lay.sf else fb
            ib2 = _join(ib, f"({k}) * {lay.si}" if lay.si != 1 else f"({k})") if lay.si else ib
            if lay.elem == "F":
                return ("F", _off(fb2, fc))
            if lay.elem == "I":
                return ("I", _off(ib2, ic))
            kind = "inst" if isinstance(lay.elem, ClassLayout) else "list"
            return (kind, lay.elem, (fb2, fc), (ib2, ic))
        raise Refused(f"a {type(node).__name__} where a variable is expected", node)

    def site(self, node, info=None) -> int:
        return self.tr.site(None if self.std else getattr(node, "lineno", None), info)

    def expr(self, node) -> str:
        if isinstance(node, ast.Constant):
            v = node.value
            if isinstance(v, bool):
                return repr(v)
            if isinstance(v, int):
                if not -_INT64 <= v < _INT64:
                    raise Refused(f"the integer {v}: the wrap-around of a 64-bit integer "
                                  "(LINT, ULINT, LWORD, LTIME) is not held in int64", node)
                return repr(v)
            if isinstance(v, float):
                if math.isnan(v):
                    return "math.nan"
                if math.isinf(v):
                    return "math.inf" if v > 0 else "(-math.inf)"
                return repr(v)
            raise Refused(f"the constant {v!r} (a STRING or other non-number)", node)
        if isinstance(node, (ast.Name, ast.Attribute, ast.Subscript)):
            if isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and \
                    node.value.id == "math" and node.attr in _MATH:
                return f"math.{node.attr}"
            r = self.ref(node)
            if r[0] in ("F", "I"):
                return f"{r[0]}[{r[1]}]"
            if r[0] == "local":
                return r[1]
            raise Refused("a whole block instance, struct or array as a value", node)
        if isinstance(node, ast.BinOp):
            op = _BINOPS.get(type(node.op))
            if op is None:
                raise Refused(f"the operator {type(node.op).__name__}", node)
            return f"({self.expr(node.left)} {op} {self.expr(node.right)})"
        if isinstance(node, ast.UnaryOp):
            return f"({_UNOPS[type(node.op)]}{self.expr(node.operand)})"
        if isinstance(node, ast.BoolOp):
            op = " and " if isinstance(node.op, ast.And) else " or "
            return "(" + op.join(f"bool({self.expr(v)})" for v in node.values) + ")"
        if isinstance(node, ast.Compare):
            parts = [self.expr(node.left)]
            for op, right in zip(node.ops, node.comparators):
                sym = _CMPOPS.get(type(op))
                if sym is None:
                    raise Refused(f"the comparison {type(op).__name__}", node)
                parts += [sym, self.expr(right)]
            return "(" + " ".join(parts) + ")"
        if isinstance(node, ast.IfExp):
            return (f"({self.expr(node.body)} if {self.expr(node.test)} "
                    f"else {self.expr(node.orelse)})")
        if isinstance(node, ast.Call):
            return self.call(node)
        raise Refused(f"a {type(node).__name__} expression", node)

    def call(self, node) -> str:
        fn = node.func
        name = fn.id if isinstance(fn, ast.Name) else getattr(fn, "attr", "?")
        if isinstance(fn, ast.Attribute) and isinstance(fn.value, ast.Name) and \
                fn.value.id == "STD" and name in _STD_REFUSED:
            raise Refused(_STD_REFUSED[name], node)
        if name.startswith("F_"):
            raise Refused(f"the FUNCTION call '{name[2:]}' (FUNCTIONs are not compiled yet)",
                          node)
        library = isinstance(fn, ast.Attribute) and isinstance(fn.value, ast.Name) and \
            fn.value.id in ("STD", "math")
        if library and name.startswith("s_"):
            raise Refused(f"a STRING function ({name[2:].upper()})", node)
        if name.startswith(("m_", "sm_", "s_")) and isinstance(fn, ast.Attribute) and \
                not library:
            raise Refused(f"the METHOD, PROPERTY or SUPER call '{name.split('_', 1)[1]}' "
                          "(OOP is not compiled)", node)
        if node.keywords:
            raise Refused("a call with named arguments", node)
        args = [self.expr(a) for a in node.args]
        if isinstance(fn, ast.Name) and fn.id in _BUILTINS:
            return f"{fn.id}({', '.join(args)})"
        if isinstance(fn, ast.Attribute) and isinstance(fn.value, ast.Name):
            if fn.value.id == "math" and fn.attr in _MATH:
                return f"math.{fn.attr}({', '.join(args)})"
            if fn.value.id == "STD":
                return self.std_call(fn.attr, node, args)
        raise Refused(f"the call '{name}'", node)

    def std_call(self, name: str, node, args: list[str]) -> str:
        if name == "index":
            lo, hi = (_const_int(a, node) for a in node.args[1:3])
            return f"index({args[0]}, {lo}, {hi}, {self.site(node, (lo, hi))})"
        if name in _SHIFTS:
            bits = _const_int(node.args[2], node)
            if bits >= 64:
                raise Refused(f"a {bits}-bit shift (64-bit integers are not held in int64)",
                              node)
            return f"{name}({args[0]}, {args[1]}, {bits})"
        if name in _TRIG:
            fn = "trig_strict" if self.tr.fp_exceptions else "trig_ieee"
            return f"{fn}({args[0]}, {self.site(node)}, {_TRIG[name]})"
        spec = _STD.get(name)
        if spec is None:
            raise Refused(f"the standard function '{name}'", node)
        fn, sited = spec
        if isinstance(fn, tuple):
            fn = fn[0] if self.tr.fp_exceptions else fn[1]
        if sited:
            args = args + [str(self.site(node))]
        return f"{fn}({', '.join(args)})"

    # statements
    def emit(self, depth: int, text: str) -> None:
        self.rows.append("    " * depth + text)

    def body(self, depth: int, stmts) -> None:
        start = len(self.rows)
        for s in stmts:
            self.stmt(depth, s)
        if len(self.rows) == start:
            self.emit(depth, "pass")

    def stmt(self, depth: int, node) -> None:
        if isinstance(node, ast.Assign):
            if len(node.targets) != 1:
                raise Refused("a chained assignment", node)
            target = node.targets[0]
            if isinstance(target, ast.Tuple):
                if not isinstance(node.value, ast.Tuple) or \
                        len(node.value.elts) != len(target.elts):
                    raise Refused("a tuple assignment", node)
                temps = []
                for v in node.value.elts:
                    self.tmp += 1
                    temps.append(f"t_{self.tmp}")
                    self.emit(depth, f"{temps[-1]} = {self.expr(v)}")
                for t, name in zip(target.elts, temps):
                    self.emit(depth, f"{self.target(t)} = {name}")
                return
            if isinstance(target, ast.Name) and target.id.startswith("_t") and \
                    isinstance(node.value, (ast.Name, ast.Attribute, ast.Subscript)):
                r = self.ref(node.value)  # a block instance's alias, or a scalar temporary
                if r[0] in ("inst", "list"):
                    fname, iname = f"a_{target.id}_f", f"a_{target.id}_i"
                    self.emit(depth, f"{fname} = {_off(*r[2])}")
                    self.emit(depth, f"{iname} = {_off(*r[3])}")
                    self.aliases[target.id] = (r[0], r[1], (fname, 0), (iname, 0))
                    return
            value = self.expr(node.value)
            self.emit(depth, f"{self.target(target)} = {value}")
            return
        if isinstance(node, ast.AugAssign):
            op = _BINOPS.get(type(node.op))
            if op is None:
                raise Refused(f"the operator {type(node.op).__name__}", node)
            value = self.expr(node.value)
            self.emit(depth, f"{self.target(node.target)} {op}= {value}")
            return
        if isinstance(node, ast.If):
            self.emit(depth, f"if {self.expr(node.test)}:")
            self.body(depth + 1, node.body)
            if node.orelse:
                self.emit(depth, "else:")
                self.body(depth + 1, node.orelse)
            return
        if isinstance(node, ast.Expr):
            call = node.value
            if isinstance(call, ast.Constant) and isinstance(call.value, str):
                return  # a docstring
            if isinstance(call, ast.Call) and isinstance(call.func, ast.Attribute) and \
                    call.func.attr == "run" and not call.args:
                r = self.ref(call.func.value)
                if r[0] != "inst":
                    raise Refused("a call of something that is not a block instance", node)
                self.tr.need(r[1])
                self.emit(depth, f"run_{r[1].name}(F, I, {_off(*r[2])}, {_off(*r[3])}, now)")
                return
            self.emit(depth, self.expr(call))
            return
        if isinstance(node, ast.Pass):
            self.emit(depth, "pass")
            return
        if isinstance(node, ast.Return) and node.value is None:
            self.emit(depth, "return")
            return
        if isinstance(node, (ast.While, ast.For)):
            raise Refused("a loop (FOR / WHILE / REPEAT: the cycle watchdog that bounds a "
                          "loop runs on the interpreter only)", node)
        raise Refused(f"a {type(node).__name__} statement", node)

    def target(self, node) -> str:
        if isinstance(node, ast.Name) and node.id not in self.aliases and \
                node.id not in ("self", "F", "I"):
            self.locals.add(node.id)
            return f"l_{node.id}"
        r = self.ref(node)
        if r[0] in ("F", "I"):
            return f"{r[0]}[{r[1]}]"
        if r[0] == "local" and r[1] != "now":
            return r[1]
        raise Refused("an assignment to a whole block instance, struct or array "
                      "(a memory copy)", node)


def _join(base: str, term: str) -> str:
    return f"{base} + {term}" if base else term


def _const_int(node, where) -> int:
    if isinstance(node, ast.Constant) and isinstance(node.value, int):
        return node.value
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
        return -_const_int(node.operand, where)
    raise Refused("a non-constant bound or width", where)


class Translator:
    def __init__(self, source: str, layout: Layout, tasks: list[str], fp_exceptions: bool,
                 inputs=()):
        self.tree = ast.parse(source)
        self.inputs = list(inputs)  # (array "F"|"I", slot, runtime._converter's expression)
        self.layout = layout
        self.tasks = tasks
        self.fp_exceptions = fp_exceptions
        self.sites: list[tuple] = []  # site -> (generated line or None, info)
        self.classes = {n.name: n for n in self.tree.body if isinstance(n, ast.ClassDef)}
        self.done: dict[str, list[str]] = {}
        self.todo: list[ClassLayout] = []

    def site(self, lineno, info=None) -> int:
        self.sites.append((lineno, info))
        return len(self.sites) - 1

    def need(self, lay: ClassLayout) -> None:
        if lay.name not in self.done and lay not in self.todo:
            self.todo.append(lay)

    def run_body(self, lay: ClassLayout):
        """The ``run`` method's AST: the generated class's, or a standard block's."""
        node = self.classes.get(lay.name)
        std = node is None
        if std:
            cls = getattr(stdlib, lay.name, None) if lay.name.startswith("FB_") else None
            if cls is None or "run" not in cls.__dict__:
                raise Refused(f"the block '{lay.name}'")
            node = ast.parse(textwrap.dedent(inspect.getsource(cls.__dict__["run"]))).body[0]
            return node, True
        for item in node.body:
            if isinstance(item, ast.FunctionDef) and item.name == "run":
                return item, False
        raise Refused(f"'{lay.name}' has no body to run", node)

    def generate(self) -> str:
        rows = ["# generated by rthmt_mj.plc.flat from the interpreter's module: do not edit",
                "import math",
                "from numba import njit",
                "from rthmt_mj.plc.flat_std import (ROUND, REAL32, acos_ieee, acos_strict, "
                "asin_ieee, asin_strict, atan, atan2, exp, expt_ieee, expt_strict, fdiv, "
                "fdiv_ieee, idiv, imod, index, limit, ln_ieee, ln_strict, log_ieee, "
                "log_strict, rol, ror, sel, shl, shr, sqrt_ieee, sqrt_strict, trig_ieee, "
                "trig_strict, trunc)",
                "", ""]
        calls = []
        for name in self.tasks:
            key = f"P_{name}"
            lay, bf, bi = self.layout.roots[key]
            self.need(lay)
            calls.append(f"    run_{lay.name}(F, I, {bf}, {bi}, now)")
        while self.todo:
            lay = self.todo.pop(0)
            node, std = self.run_body(lay)
            fn = _Fn(self, lay, std)
            fn.body(1, node.body)
            self.done[lay.name] = fn.rows
            rows += ["@njit(cache=True)", f"def run_{lay.name}(F, I, bf, bi, now):", *fn.rows,
                     "", ""]
        rows += ["@njit(cache=True)", "def scan(F, I, now):", *calls, "", ""]
        # the %I* image: raw values in a buffer, converted as the interpreter converts them
        # (runtime._converter), each only where present (its flag), then the scan
        rows += ["@njit(cache=True)", "def scan_io(F, I, raw, present, now):"]
        for k, (kind, slot, conv) in enumerate(self.inputs):
            rows += [f"    if present[{k}]:", f"        {kind}[{slot}] = {_input_code(conv, k)}"]
        rows += ["    scan(F, I, now)", ""]
        return "\n".join(rows) + "\n"


def _input_code(conv: str, k: int) -> str:
    """runtime._converter's expression of ``v`` on the raw buffer's float64 ``raw[k]``:
    every integer input is at most 32 bits wide (wider ones are refused), and a value the rig
    sends it (an int below 2**53 or a float) is exact in a double; int() truncates as
    Python's."""
    x = f"raw[{k}]"
    if any(int(c) >= 1 << 33 for c in re.findall(r"\d+", conv)):
        raise Refused(f"a 64-bit integer input ({conv}): a double holds 53 bits exactly")
    if conv == "bool(v)":
        return f"({x} != 0)"
    if conv == "float(v)":
        return x
    if conv == "to_real32(v)":
        return f"REAL32({x})"
    if conv.startswith(("int(v)", "((int(v)")):
        return conv.replace("int(v)", f"int({x})")
    raise Refused(f"the input conversion {conv}")


# ---------------------------------------------------------------- build and load
@dataclass
class Kernel:
    scan: object
    scan_io: object
    layout: Layout
    sites: list
    path: Path


def _kernel_dir() -> Path | None:
    from .cache import cache_dir

    d = cache_dir()
    return None if d is None else d.parent / "plc_flat"


MAX_KERNELS = 256  # generated files kept (the newest used), with numba's cache of each


def _prune(folder: Path) -> None:
    """Keep the MAX_KERNELS newest kernels; an older one goes with its numba cache files
    (``__pycache__/plc_<digest>.*``). Another process's file in use is only re-made."""
    files = sorted(folder.glob("plc_*.py"), key=lambda p: p.stat().st_mtime, reverse=True)
    for old in files[MAX_KERNELS:]:
        for cached in (folder / "__pycache__").glob(f"{old.stem}.*"):
            cached.unlink(missing_ok=True)
        old.unlink(missing_ok=True)


def build(project, tasks: list[str], fp_exceptions: bool, inputs=None) -> Kernel:
    """The compiled scan of ``project`` (a fresh CompiledProject, its objects at their initial
    values) for the task's programs, or PLCCompileError naming the ST file:line of the first
    construct the compiled path does not take. ``inputs(layout)``: the mapped inputs as
    (array, slot, conversion), for ``scan_io``."""
    try:
        layout = Layout(project.namespace)
    except OverflowError:
        raise PLCCompileError("the compiled PLC path does not take an initial value beyond "
                              "int64 (a 64-bit unsigned integer); run this PLC on the "
                              "interpreter (rthmt.plc_engine = \"interpreted\")") from None
    tr = Translator(project.source, layout, tasks, fp_exceptions,
                    inputs(layout) if inputs else ())
    try:
        text = tr.generate()
    except Refused as exc:
        file, line = (project.origin[exc.lineno - 1] if exc.lineno and
                      exc.lineno <= len(project.origin) else (None, None))
        raise PLCCompileError(f"the compiled PLC path does not take {exc.what}; run this PLC "
                              "on the interpreter (rthmt.plc_engine = \"interpreted\")",
                              file, line) from None
    digest = hashlib.sha256(f"{FORMAT}|{text}".encode()).hexdigest()[:24]
    folder = _kernel_dir()
    if folder is None:  # caches off: a private folder for this process
        import tempfile
        folder = Path(tempfile.mkdtemp(prefix="rthmt_plc_flat_"))
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"plc_{digest}.py"
    if not path.exists() or path.read_text() != text:
        tmp = path.with_suffix(f".{id(text)}.tmp")
        tmp.write_text(text)
        tmp.replace(path)
        _prune(folder)
    else:
        try:
            os.utime(path)  # the newest use, for _prune
        except OSError:
            pass
    modname = f"rthmt_plc_flat_{digest}"
    module = sys.modules.get(modname)
    if module is None:
        spec = importlib.util.spec_from_file_location(modname, path)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        sys.modules[modname] = module
    return Kernel(module.scan, module.scan_io, layout, tr.sites, path)
