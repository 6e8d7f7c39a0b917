"""Compile the blark syntax tree into Python, once: one class per PROGRAM and FUNCTION_BLOCK,
one function per FUNCTION. A scan then runs plain Python, with no tree walking.

Semantics follow IEC 61131-3 as TwinCAT implements them: identifiers are case-insensitive;
integer results wrap to the width of the variable they are stored in (intermediate results are
computed wide, as TwinCAT does in 32/64-bit registers); REAL variables hold IEEE singles;
integer '/' truncates towards zero and MOD keeps the dividend's sign; division by zero and array
bound violations are PLC exceptions.
"""
from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import blark.transform as T

from . import stdlib
from .errors import PLCCompileError
from .frontend import Unit, parse_file
from .types import ANY_INT, ANY_REAL, ELEMENTARY, Elementary

BOOL, LREAL, REAL, TIME, DINT = (ELEMENTARY[n] for n in ("BOOL", "LREAL", "REAL", "TIME", "DINT"))


@dataclass(frozen=True)
class ArrayT:
    elem: object
    lo: int
    hi: int


@dataclass(frozen=True)
class FBT:
    name: str  # lowercase POU name or standard FB name


@dataclass
class Var:
    name: str
    display: str
    type: object
    init: object  # blark node or None
    section: str  # var, input, output, in_out, temp, global, stat
    location: str | None
    line: int | None


@dataclass
class POU:
    kind: str  # program, function_block, function
    name: str
    display: str
    file: str
    unit: Unit
    decl: object
    vars: dict[str, Var] = field(default_factory=dict)
    return_type: object = None
    body: list = field(default_factory=list)
    body_unit: Unit | None = None


class _Lines:
    """Generated source with the ST file:line behind each generated line."""

    def __init__(self):
        self.rows: list[str] = []
        self.origin: list[tuple[str | None, int | None]] = []

    def add(self, indent: int, text: str, origin=(None, None)):
        self.rows.append("    " * indent + text)
        self.origin.append(origin)


def _lower(tok) -> str:
    return str(tok).lower()


def _int_literal(text: str, base: int) -> int:
    return int(str(text).replace("_", ""), base)


class Compiler:
    def __init__(self):
        self.pous: dict[str, POU] = {}
        self.globals: dict[str, Var] = {}
        self.gvls: dict[str, set[str]] = {}
        self.global_file: dict[str, str] = {}
        self._tmp = 0

    # ------------------------------------------------------------------ collection
    def add_files(self, paths) -> None:
        pending_impl = []
        for path in paths:
            for unit in parse_file(path):
                item = unit.item
                if isinstance(item, T.GlobalVariableDeclarations):
                    name = str(item.name) if item.name else Path(unit.file).stem
                    self._add_gvl(name, item, unit)
                elif isinstance(item, (T.Program, T.FunctionBlock, T.Function)):
                    self._add_pou(item, unit)
                elif isinstance(item, T.StatementList):
                    pending_impl.append(unit)
                elif isinstance(item, (T.Method, T.Property, T.Action)):
                    raise PLCCompileError(f"{type(item).__name__.upper()} is not supported",
                                          unit.file, unit.file_line(item.meta.line))
                elif isinstance(item, T.DataTypeDeclaration):
                    raise PLCCompileError("DUT type declarations (TYPE ... END_TYPE) are not "
                                          "supported", unit.file, unit.file_line(item.meta.line))
                else:
                    raise PLCCompileError(f"{type(item).__name__} is not supported",
                                          unit.file, unit.file_line(getattr(item.meta, "line", None)))
        for unit in pending_impl:
            owner = (unit.identifier or "").split("/")[0].lower()
            if owner not in self.pous:
                raise PLCCompileError("implementation without a declaration", unit.file)
            self.pous[owner].body = list(unit.item.statements)
            self.pous[owner].body_unit = unit

    def _add_gvl(self, name: str, item, unit: Unit) -> None:
        names = self.gvls.setdefault(name.lower(), set())
        for decl in item.items:
            for var in self._declare(decl, "global", unit):
                if var.name in self.globals:
                    raise PLCCompileError(f"global '{var.display}' is declared twice", unit.file,
                                          var.line)
                self.globals[var.name] = var
                self.global_file[var.name] = unit.file
                names.add(var.name)

    def _add_pou(self, item, unit: Unit) -> None:
        kind = {T.Program: "program", T.FunctionBlock: "function_block",
                T.Function: "function"}[type(item)]
        line = unit.file_line(item.meta.line)
        if kind == "function_block" and (item.extends or item.implements):
            raise PLCCompileError("FUNCTION_BLOCK inheritance is not supported" if item.extends
                                  else "FUNCTION_BLOCK IMPLEMENTS (interfaces) is not supported",
                                  unit.file, line)
        name = _lower(item.name)
        if name in self.pous:
            raise PLCCompileError(f"POU '{item.name}' is defined twice", unit.file, line)
        pou = POU(kind, name, str(item.name), unit.file, unit, item)
        sections = {T.VariableDeclarations: "var", T.InputDeclarations: "input",
                    T.OutputDeclarations: "output", T.InputOutputDeclarations: "in_out",
                    T.TemporaryVariableDeclarations: "temp", T.StaticDeclarations: "stat",
                    T.IncompleteLocatedVariableDeclarations: "var",
                    T.LocatedVariableDeclarations: "var"}
        for block in item.declarations:
            section = sections.get(type(block))
            if section is None:
                raise PLCCompileError(f"{type(block).__name__} is not supported", unit.file,
                                      unit.file_line(block.meta.line))
            for decl in block.items:
                for var in self._declare(decl, section, unit):
                    if var.name in pou.vars:
                        raise PLCCompileError(f"variable '{var.display}' is declared twice",
                                              unit.file, var.line)
                    pou.vars[var.name] = var
        if kind == "function":
            pou.return_type = self._type_of_spec(item.return_type, unit, line) if item.return_type else None
        if item.body is not None:
            pou.body = list(item.body.statements)
            pou.body_unit = unit
        self.pous[name] = pou

    def _declare(self, decl, section: str, unit: Unit) -> list[Var]:
        line = unit.file_line(decl.meta.line)
        if isinstance(decl, (T.VariableOneInitDeclaration, T.GlobalVariableDeclaration)):
            if isinstance(decl, T.GlobalVariableDeclaration):
                spec_vars = decl.spec.variables
                init = decl.init
            else:
                spec_vars = decl.variables
                init = decl.init
            typ, value = self._init_type(init, unit, line)
            out = []
            for dv in spec_vars:
                if isinstance(decl, T.GlobalVariableDeclaration):
                    name, loc = dv, decl.spec.location
                else:
                    name, loc = dv.variable.name, getattr(dv, "location", None)
                loc = None if loc is None else str(getattr(loc, "value", loc))
                out.append(Var(_lower(name), str(name), typ, value, section, loc, line))
            return out
        if isinstance(decl, T.ArrayVariableInitDeclaration):
            typ, value = self._init_type(decl.init, unit, line)
            return [Var(_lower(dv.variable.name), str(dv.variable.name), typ, value, section,
                        None, line) for dv in decl.variables]
        if isinstance(decl, (T.FunctionBlockNameDeclaration,)):
            typ = FBT(_lower(decl.spec))
            return [Var(_lower(v), str(v), typ, None, section, None, line) for v in decl.variables]
        raise PLCCompileError(f"declaration form {type(decl).__name__} is not supported",
                              unit.file, line)

    def _init_type(self, init, unit, line):
        if isinstance(init, T.TypeInitialization):
            return self._type_of_spec(init.spec, unit, line), init.value
        if isinstance(init, T.ArrayTypeInitialization):
            return self._type_of_spec(init.spec, unit, line), init.value
        if isinstance(init, T.StringTypeInitialization):
            return ELEMENTARY["STRING"], getattr(init, "value", None)
        raise PLCCompileError(f"initialization form {type(init).__name__} is not supported",
                              unit.file, line)

    def _type_of_spec(self, spec, unit, line):
        if isinstance(spec, T.IndirectSimpleSpecification) and spec.indirection is not None:
            raise PLCCompileError("POINTER and REFERENCE are not supported", unit.file, line)
        if isinstance(spec, T.SimpleSpecification):
            return self._type_name(spec.type, unit, line)
        if isinstance(spec, T.ArraySpecification):
            if len(spec.subranges) != 1:
                raise PLCCompileError("multi-dimensional arrays are not supported", unit.file, line)
            sub = spec.subranges[0]
            if not isinstance(sub, T.PartialSubrange):
                raise PLCCompileError("open array bounds are not supported", unit.file, line)
            lo = self._const_int(sub.start, unit, line)
            hi = self._const_int(sub.stop, unit, line)
            elem = self._type_name(spec.type.type_name, unit, line)
            return ArrayT(elem, lo, hi)
        if isinstance(spec, T.StringTypeSpecification):
            return ELEMENTARY["STRING"]
        if isinstance(spec, (str, )) or hasattr(spec, "type"):
            return self._type_name(getattr(spec, "type", spec), unit, line)
        raise PLCCompileError(f"type specification {type(spec).__name__} is not supported",
                              unit.file, line)

    def _type_name(self, name, unit, line):
        text = str(getattr(name, "type_name", name))
        up = text.upper()
        if up in ELEMENTARY:
            return ELEMENTARY[up]
        if up in ("POINTER", "REFERENCE") or up.startswith("POINTER") or up.startswith("REFERENCE"):
            raise PLCCompileError("POINTER and REFERENCE are not supported", unit.file, line)
        return FBT(text.lower())

    def _const_int(self, node, unit, line) -> int:
        if isinstance(node, T.Integer):
            return _int_literal(node.value, 10)
        if isinstance(node, T.UnaryOperation) and str(node.op) == "-":
            return -self._const_int(node.expr, unit, line)
        raise PLCCompileError("array bounds must be integer literals", unit.file, line)

    # ------------------------------------------------------------------ generation
    def generate(self) -> tuple[str, list]:
        out = _Lines()
        out.add(0, "# generated from Structured Text by rthmt_mj.plc.compiler")
        for fb in self.pous.values():
            for var in fb.vars.values():
                self._check_type(var.type, fb.file, var.line)
        for var in self.globals.values():
            self._check_type(var.type, self.global_file[var.name], var.line)
        # globals container
        gnames = sorted(self.globals)
        out.add(0, "class Globals:")
        out.add(1, f"__slots__ = {tuple('v_' + n for n in gnames)!r}")
        out.add(1, "def __init__(self):")
        if not gnames:
            out.add(2, "pass")
        for n in gnames:
            var = self.globals[n]
            scope = _Scope(self, None, self.global_file[n])
            out.add(2, f"self.v_{n} = {scope.initial(var)}", (self.global_file[n], var.line))
        out.add(0, "G = Globals()")
        for pou in self.pous.values():
            if pou.kind == "function":
                self._gen_function(out, pou)
            else:
                self._gen_class(out, pou)
        for pou in self.pous.values():
            if pou.kind == "program":
                out.add(0, f"P_{pou.name} = PB_{pou.name}()")
        return "\n".join(out.rows) + "\n", out.origin

    def _check_type(self, typ, file, line):
        if isinstance(typ, ArrayT):
            self._check_type(typ.elem, file, line)
        elif isinstance(typ, FBT):
            if typ.name.upper() not in stdlib.STANDARD_FBS and (
                    typ.name not in self.pous or self.pous[typ.name].kind != "function_block"):
                raise PLCCompileError(f"unknown type '{typ.name}'", file, line)

    def _gen_class(self, out: _Lines, pou: POU) -> None:
        scope = _Scope(self, pou, pou.file)
        names = [f"v_{n}" for n in pou.vars]
        out.add(0, f"class PB_{pou.name}:")
        out.add(1, f"__slots__ = {tuple(names)!r}")
        inputs = tuple(n for n, v in pou.vars.items() if v.section in ("input", "in_out"))
        outputs = tuple(n for n, v in pou.vars.items() if v.section in ("output", "in_out"))
        out.add(1, f"INPUTS = {inputs!r}")
        out.add(1, f"OUTPUTS = {outputs!r}")
        out.add(1, "def __init__(self):")
        if not pou.vars:
            out.add(2, "pass")
        for n, var in pou.vars.items():
            out.add(2, f"self.v_{n} = {scope.initial(var)}", (pou.file, var.line))
        out.add(1, "def run(self):")
        body_unit = pou.body_unit or pou.unit
        scope.unit = body_unit
        start = len(out.rows)
        temps = [v for v in pou.vars.values() if v.section == "temp"]
        for var in temps:  # VAR_TEMP starts fresh every call
            out.add(2, f"self.v_{var.name} = {scope.initial(var)}", (pou.file, var.line))
        scope.statements(out, 2, pou.body)
        if len(out.rows) == start:
            out.add(2, "pass")

    def _gen_function(self, out: _Lines, pou: POU) -> None:
        scope = _Scope(self, pou, pou.file, function=True)
        inputs = [v for v in pou.vars.values() if v.section == "input"]
        if any(v.section in ("output", "in_out") for v in pou.vars.values()):
            raise PLCCompileError("VAR_OUTPUT and VAR_IN_OUT in a FUNCTION are not supported",
                                  pou.file, pou.unit.file_line(pou.decl.meta.line))
        args = ", ".join(f"v_{v.name}={scope.initial(v)}" for v in inputs)
        out.add(0, f"def F_{pou.name}({args}):", (pou.file, pou.unit.file_line(pou.decl.meta.line)))
        ret = pou.return_type
        out.add(1, f"v_{pou.name} = {scope.default_code(ret) if ret else 'None'}")
        for v in pou.vars.values():
            if v.section != "input":
                out.add(1, f"v_{v.name} = {scope.initial(v)}", (pou.file, v.line))
        scope.unit = pou.body_unit or pou.unit
        scope.statements(out, 1, pou.body)
        out.add(1, f"return v_{pou.name}")


class _Scope:
    """Name resolution and code generation inside one POU."""

    def __init__(self, compiler: Compiler, pou: POU | None, file: str, function: bool = False):
        self.c = compiler
        self.pou = pou
        self.file = file
        self.function = function
        self.unit: Unit | None = pou.unit if pou else None
        self.loop_depth = 0

    # -------------------------------------------------------------- helpers
    def line(self, node) -> int | None:
        meta = getattr(node, "meta", None)
        ln = getattr(meta, "line", None) if meta is not None else None
        return self.unit.file_line(ln) if self.unit else ln

    def error(self, message: str, node=None) -> PLCCompileError:
        return PLCCompileError(message, self.file, self.line(node) if node is not None else None)

    def tmp(self) -> str:
        self.c._tmp += 1
        return f"_t{self.c._tmp}"

    def default_code(self, typ) -> str:
        if isinstance(typ, Elementary):
            return {"bool": "False", "real": "0.0", "string": "''"}.get(typ.kind, "0")
        if isinstance(typ, ArrayT):
            return f"[{self.default_code(typ.elem)} for _ in range({typ.hi - typ.lo + 1})]"
        if isinstance(typ, FBT):
            if typ.name.upper() in stdlib.STANDARD_FBS:
                return f"STD.FB_{typ.name.upper()}()"
            return f"PB_{typ.name}()"
        raise self.error(f"no default for {typ}")

    def initial(self, var: Var) -> str:
        if var.init is None:
            return self.default_code(var.type)
        if isinstance(var.type, ArrayT):
            if isinstance(var.init, T.ArrayInitialization):
                values = []

                def flatten(init):
                    for el in init.elements:
                        count = 1 if el.count is None else int(str(el.count))
                        if isinstance(el.element, T.ArrayInitialization):
                            for _ in range(count):
                                flatten(el.element)
                            continue
                        code, t = self.expr(el.element)
                        values.extend([self.coerce(code, t, var.type.elem)] * count)
                flatten(var.init)
                n = var.type.hi - var.type.lo + 1
                if len(values) > n:
                    raise self.error(f"too many initial values for '{var.display}'", var.init)
                values += [self.default_code(var.type.elem)] * (n - len(values))
                return "[" + ", ".join(values) + "]"
            raise self.error("unsupported array initialization", var.init)
        if isinstance(var.type, FBT):
            raise self.error("initializing function block instances is not supported", var.init)
        code, t = self.expr(var.init)
        return self.coerce(code, t, var.type)

    # -------------------------------------------------------------- names
    def lookup(self, name: str, node):
        """Resolve an unqualified name: (code, type) or ('program'|'gvl', name)."""
        key = name.lower()
        if self.pou is not None:
            if self.function and key == self.pou.name:
                return f"v_{key}", self.pou.return_type
            var = self.pou.vars.get(key)
            if var is not None:
                code = f"v_{key}" if self.function else f"self.v_{key}"
                return code, var.type
        var = self.c.globals.get(key)
        if var is not None:
            return f"G.v_{key}", var.type
        if key in self.c.pous and self.c.pous[key].kind == "program":
            return ("program", key)
        if key in self.c.gvls or key == "gvl":
            return ("gvl", key)
        raise self.error(f"unknown name '{name}'", node)

    def member(self, base, field_name: str, node):
        code, typ = base
        key = field_name.lower()
        if code == "program":
            prog = self.c.pous[typ]
            var = prog.vars.get(key)
            if var is None:
                raise self.error(f"program '{prog.display}' has no variable '{field_name}'", node)
            return f"P_{typ}.v_{key}", var.type
        if code == "gvl":
            if key not in self.c.gvls.get(typ, self.c.globals):
                raise self.error(f"global list '{typ}' has no variable '{field_name}'", node)
            return f"G.v_{key}", self.c.globals[key].type
        if isinstance(typ, FBT):
            std = stdlib.STANDARD_FBS.get(typ.name.upper())
            if std is not None:
                if key not in std.TYPES:
                    raise self.error(f"{typ.name.upper()} has no member '{field_name}'", node)
                return f"{code}.v_{key}", ELEMENTARY[std.TYPES[key]]
            fb = self.c.pous[typ.name]
            var = fb.vars.get(key)
            if var is None:
                raise self.error(f"'{fb.display}' has no member '{field_name}'", node)
            return f"{code}.v_{key}", var.type
        raise self.error(f"'{field_name}' selected from a value that has no members", node)

    def variable(self, node):
        """(code, type) of a variable reference; bit access returns ('bit', code, type, n)."""
        if isinstance(node, T.SimpleVariable):
            return self.lookup(str(node.name), node)
        if isinstance(node, T.MultiElementVariable):
            base = self.lookup(str(node.name.name), node)
            for k, el in enumerate(node.elements):
                if isinstance(el, T.FieldSelector):
                    fld = el.field
                    if isinstance(fld, T.SimpleVariable):
                        base = self.member(base, str(fld.name), node)
                        continue
                    # bit access: w.3
                    code, typ = base
                    if not (isinstance(typ, Elementary) and typ.is_integer):
                        raise self.error("bit access on a value that is not an integer", node)
                    bit = int(str(fld))
                    if bit >= typ.bits:
                        raise self.error(f"bit {bit} outside a {typ.bits}-bit {typ.name}", node)
                    if k != len(node.elements) - 1:
                        raise self.error("selection after a bit access", node)
                    return ("bit", code, typ, bit)
                if isinstance(el, T.SubscriptList):
                    code, typ = base
                    if not isinstance(typ, ArrayT):
                        raise self.error("index on a value that is not an array", node)
                    if len(el.subscripts) != 1:
                        raise self.error("multi-dimensional index is not supported", node)
                    icode, itype = self.expr(el.subscripts[0])
                    base = (f"{code}[STD.index({icode}, {typ.lo}, {typ.hi})]", typ.elem)
                    continue
                raise self.error(f"{type(el).__name__} is not supported", node)
            return base
        raise self.error(f"{type(node).__name__} is not a variable", node)

    # -------------------------------------------------------------- expressions
    def expr(self, node):
        """(python code, type) of an expression."""
        if isinstance(node, T.Boolean):
            return ("True" if str(node.value).upper() in ("TRUE", "1") else "False"), BOOL
        if isinstance(node, (T.BinaryInteger, T.BinaryBitString)):
            return self._typed_int(node, 2)
        if isinstance(node, (T.OctalInteger, T.OctalBitString)):
            return self._typed_int(node, 8)
        if isinstance(node, (T.HexInteger, T.HexBitString)):
            return self._typed_int(node, 16)
        if isinstance(node, (T.Integer, T.BitString)):
            return self._typed_int(node, 10)
        if isinstance(node, T.Real):
            value = float(str(node.value).replace("_", ""))
            tname = str(node.type_name).upper() if node.type_name else None
            typ = ELEMENTARY[tname] if tname else ANY_REAL
            if typ.is_integer:
                raise self.error("a REAL literal typed as an integer", node)
            return repr(value), typ
        if isinstance(node, T.Duration):
            ms = 0.0
            for part, scale in (("days", 86400000), ("hours", 3600000), ("minutes", 60000),
                                ("seconds", 1000), ("milliseconds", 1)):
                v = getattr(node, part)
                if v is not None:
                    ms += float(str(v).replace("_", "")) * scale
            if node.negative:
                ms = -ms
            return str(int(round(ms))), TIME
        if isinstance(node, T.String):
            return repr(str(node.value)[1:-1]), ELEMENTARY["STRING"]
        if isinstance(node, T.ParenthesizedExpression):
            code, typ = self.expr(node.expr)
            return f"({code})", typ
        if isinstance(node, T.BracketedExpression):
            code, typ = self.expr(node.expression)
            return f"({code})", typ
        if isinstance(node, T.UnaryOperation):
            return self._unary(node)
        if isinstance(node, T.BinaryOperation):
            return self._binary(node)
        if isinstance(node, T.FunctionCall):
            return self._call_expr(node)
        if isinstance(node, (T.SimpleVariable, T.MultiElementVariable)):
            res = self.variable(node)
            if res[0] == "bit":
                _, code, typ, bit = res
                return f"(({code} >> {bit}) & 1 == 1)", BOOL
            if res[0] in ("program", "gvl"):
                raise self.error(f"'{res[1]}' is not a value", node)
            return res
        if isinstance(node, T.DirectVariable):
            raise self.error("direct addresses (%IX0.0) are not supported; use AT %I* with an "
                             "I/O mapping", node)
        raise self.error(f"{type(node).__name__} is not supported in expressions", node)

    def _typed_int(self, node, base):
        text = str(node.value)
        if "#" in text:  # 16#FF inside a bit string literal
            b, text = text.split("#", 1)
            base = int(b)
        value = _int_literal(text, base)
        tname = getattr(node, "type_name", None)
        if tname:
            typ = ELEMENTARY[str(tname).upper()]
            if typ.kind == "bool":
                return ("True" if value else "False"), BOOL
            if typ.is_real:
                return repr(float(value)), typ
            return str(value), typ
        return str(value), ANY_INT

    def _unary(self, node):
        op = str(node.op).upper()
        code, typ = self.expr(node.expr)
        if op == "NOT":
            if typ == BOOL:
                return f"(not {code})", BOOL
            if isinstance(typ, Elementary) and typ.is_integer:
                return f"((~{code}) & {(1 << typ.bits) - 1})", typ
            raise self.error("NOT needs a BOOL or a bit string", node)
        if op == "-":
            return f"(-{code})", typ
        if op == "+":
            return code, typ
        raise self.error(f"operator {op} is not supported", node)

    @staticmethod
    def _promote(a, b):
        if not (isinstance(a, Elementary) and isinstance(b, Elementary)):
            return a
        if a.is_real or b.is_real:
            if LREAL in (a, b) or ANY_REAL in (a, b):
                if REAL in (a, b) and (ANY_REAL in (a, b)) and LREAL not in (a, b):
                    return REAL
                return LREAL
            return REAL
        if a == ANY_INT:
            return b
        if b == ANY_INT:
            return a
        return a if a.bits >= b.bits else b

    def _binary(self, node):
        op = str(node.op).upper()
        lc, lt = self.expr(node.left)
        rc, rt = self.expr(node.right)
        num = lambda t: isinstance(t, Elementary) and (t.is_integer or t.is_real)  # noqa: E731
        if op in ("+", "-", "*"):
            if not (num(lt) and num(rt)):
                raise self.error(f"'{op}' needs numbers", node)
            return f"({lc} {op} {rc})", self._promote(lt, rt)
        if op == "/":
            typ = self._promote(lt, rt)
            fn = "STD.fdiv" if typ.is_real else "STD.idiv"
            return f"{fn}({lc}, {rc})", typ
        if op == "MOD":
            typ = self._promote(lt, rt)
            if typ.is_real:
                raise self.error("MOD needs integers", node)
            return f"STD.imod({lc}, {rc})", typ
        if op == "**":
            return f"STD.expt({lc}, {rc})", LREAL
        if op in ("=", "<>", "<", ">", "<=", ">="):
            py = {"=": "==", "<>": "!="}.get(op, op)
            return f"({lc} {py} {rc})", BOOL
        if op in ("AND", "&", "OR", "XOR", "AND_THEN", "OR_ELSE"):
            if lt == BOOL and rt == BOOL:
                py = {"AND": "and", "&": "and", "OR": "or", "XOR": "!=", "AND_THEN": "and",
                      "OR_ELSE": "or"}[op]
                return f"({lc} {py} {rc})", BOOL
            if isinstance(lt, Elementary) and isinstance(rt, Elementary) and lt.is_integer and rt.is_integer:
                py = {"AND": "&", "&": "&", "OR": "|", "XOR": "^"}.get(op)
                if py is None:
                    raise self.error(f"{op} needs BOOL operands", node)
                return f"({lc} {py} {rc})", self._promote(lt, rt)
            raise self.error(f"{op} needs two BOOLs or two bit strings", node)
        raise self.error(f"operator {op} is not supported", node)

    # -------------------------------------------------------------- calls
    def _args(self, node):
        positional, named, outputs = [], {}, []
        for p in node.parameters:
            if isinstance(p, T.OutputParameterAssignment):
                outputs.append(p)
            elif p.name is None:
                positional.append(p.value)
            else:
                named[_lower(p.name.name)] = p.value
        return positional, named, outputs

    def _call_expr(self, node):
        name = str(node.name.name) if isinstance(node.name, T.SimpleVariable) else None
        if name is None:
            raise self.error("calls through member access are not supported", node)
        up = name.upper()
        positional, named, outputs = self._args(node)
        if outputs:
            raise self.error("output assignments (=>) in a function call are not supported", node)
        key = name.lower()
        if key in self.c.pous and self.c.pous[key].kind == "function":
            fn = self.c.pous[key]
            inputs = [v for v in fn.vars.values() if v.section == "input"]
            if len(positional) > len(inputs):
                raise self.error(f"'{fn.display}' takes {len(inputs)} inputs", node)
            args = []
            for k, var in enumerate(inputs):
                if k < len(positional):
                    code, t = self.expr(positional[k])
                elif var.name in named:
                    code, t = self.expr(named.pop(var.name))
                else:
                    continue
                args.append(f"v_{var.name}={self.coerce(code, t, var.type)}")
            if named:
                raise self.error(f"'{fn.display}' has no input '{next(iter(named))}'", node)
            return f"F_{key}({', '.join(args)})", fn.return_type
        if named:
            positional = positional + list(named.values())
        return self._std_call(up, positional, node)

    def _std_call(self, up: str, args, node):
        codes = [self.expr(a) for a in args]
        c = [x for x, _ in codes]
        ts = [t for _, t in codes]

        def need(n):
            if len(codes) != n:
                raise self.error(f"{up} takes {n} argument{'s' if n > 1 else ''}", node)

        conv = re.fullmatch(r"([A-Z]+)_TO_([A-Z]+)", up) or re.fullmatch(r"TO_([A-Z]+)", up)
        if conv:
            target = conv.group(conv.lastindex)
            if target not in ELEMENTARY:
                raise self.error(f"unknown conversion {up}", node)
            need(1)
            src = conv.group(1) if conv.lastindex == 2 else None
            if src and src not in ELEMENTARY:
                raise self.error(f"unknown conversion {up}", node)
            ttype = ELEMENTARY[target]
            if ttype.kind == "bool":
                return f"({c[0]} != 0)", BOOL
            return self.coerce(c[0], ts[0], ttype, explicit=True), ttype
        if up in ("TRUNC", "TRUNC_INT"):
            need(1)
            t = DINT if up == "TRUNC" else ELEMENTARY["INT"]
            return self.coerce(f"STD.trunc({c[0]})", ANY_INT, t), t
        real_fns = {"SIN": "math.sin", "COS": "math.cos", "TAN": "math.tan", "ASIN": "math.asin",
                    "ACOS": "math.acos", "ATAN": "math.atan", "EXP": "math.exp",
                    "SQRT": "STD.sqrt", "LN": "STD.ln", "LOG": "STD.log10"}
        if up in real_fns:
            need(1)
            rt = REAL if ts[0] == REAL else LREAL
            return f"{real_fns[up]}({c[0]})", rt
        if up == "ATAN2":
            need(2)
            return f"math.atan2({c[0]}, {c[1]})", LREAL
        if up == "EXPT":
            need(2)
            return f"STD.expt({c[0]}, {c[1]})", REAL if ts[0] == REAL else LREAL
        if up == "ABS":
            need(1)
            return f"abs({c[0]})", ts[0]
        if up in ("MIN", "MAX"):
            if len(c) < 2:
                raise self.error(f"{up} takes at least 2 arguments", node)
            typ = ts[0]
            for t in ts[1:]:
                typ = self._promote(typ, t)
            return f"{up.lower()}({', '.join(c)})", typ
        if up == "LIMIT":
            need(3)
            return f"STD.limit({c[0]}, {c[1]}, {c[2]})", self._promote(ts[1], self._promote(ts[0], ts[2]))
        if up == "SEL":
            need(3)
            return f"STD.sel({c[0]}, {c[1]}, {c[2]})", self._promote(ts[1], ts[2])
        if up == "MUX":
            if len(c) < 2:
                raise self.error("MUX takes a selector and values", node)
            typ = ts[1]
            for t in ts[2:]:
                typ = self._promote(typ, t)
            return f"STD.mux({', '.join(c)})", typ
        if up in ("SHL", "SHR", "ROL", "ROR"):
            need(2)
            t = ts[0]
            if not (isinstance(t, Elementary) and t.is_integer):
                raise self.error(f"{up} needs an integer or bit string", node)
            bits = t.bits if t != ANY_INT else 32
            return f"STD.{up.lower()}({c[0]}, {c[1]}, {bits})", t
        if up == "MOVE":
            need(1)
            return c[0], ts[0]
        raise self.error(f"unknown function '{up}'", node)

    # -------------------------------------------------------------- coercion
    def coerce(self, code: str, src, dst, explicit: bool = False) -> str:
        if isinstance(dst, (ArrayT, FBT)) or dst is None:
            if src != dst:
                raise PLCCompileError(f"cannot assign {src} to {dst}", self.file)
            return code
        if not isinstance(src, Elementary):
            raise PLCCompileError(f"cannot convert {src} to {dst.name}", self.file)
        if dst.kind == "bool":
            return code if src == BOOL else f"({code} != 0)"
        if dst.kind == "string":
            return code if src.kind == "string" else f"str({code})"
        if dst.is_real:
            if src == dst or (src == ANY_REAL and dst == LREAL):
                return code
            if dst.bits == 32:
                if re.fullmatch(r"-?[0-9.]+(e-?[0-9]+)?", code):
                    return repr(float(__import__("rthmt_mj.plc.types", fromlist=["x"]).to_real32(float(code))))
                return f"STD.REAL32({code})"
            return f"float({code})"
        # integer destination
        if src.is_real:
            code = f"STD.ROUND({code})"
        elif src == BOOL:
            code = f"int({code})"
        elif src == dst and re.fullmatch(r"[\w.\[\]]+", code) and not code.isdigit():
            return code  # a plain copy of a variable of the same type
        if re.fullmatch(r"-?\d+", code):
            value = int(code)
            from .types import wrap_signed, wrap_unsigned
            return str(wrap_signed(value, dst.bits) if dst.signed else wrap_unsigned(value, dst.bits))
        mask = (1 << dst.bits) - 1
        if dst.signed:
            half = 1 << (dst.bits - 1)
            return f"(((({code}) + {half}) & {mask}) - {half})"
        return f"(({code}) & {mask})"

    # -------------------------------------------------------------- statements
    def statements(self, out: _Lines, ind: int, stmts) -> None:
        if isinstance(stmts, T.StatementList):
            stmts = stmts.statements
        if not stmts:
            out.add(ind, "pass")
            return
        for st in stmts:
            self.statement(out, ind, st)

    def _body(self, out, ind, stmts):
        n = len(out.rows)
        self.statements(out, ind, stmts or [])
        if len(out.rows) == n:
            out.add(ind, "pass")

    def assign(self, out, ind, target, code, typ, origin):
        res = self.variable(target)
        if res[0] in ("program", "gvl"):
            raise self.error("cannot assign to a program or global list", target)
        if res[0] == "bit":
            _, base, btyp, bit = res
            value = self.coerce(code, typ, BOOL)
            mask = (1 << btyp.bits) - 1
            out.add(ind, f"{base} = ({base} | {1 << bit}) if {value} else ({base} & {mask ^ (1 << bit)})",
                    origin)
            return
        tcode, ttype = res
        out.add(ind, f"{tcode} = {self.coerce(code, typ, ttype)}", origin)

    def statement(self, out: _Lines, ind: int, st) -> None:
        origin = (self.file, self.line(st))
        if isinstance(st, T.AssignmentStatement):
            code, typ = self.expr(st.expression)
            if len(st.variables) == 1:
                self.assign(out, ind, st.variables[0], code, typ, origin)
            else:
                tmp = self.tmp()
                out.add(ind, f"{tmp} = {code}", origin)
                for var in st.variables:
                    self.assign(out, ind, var, tmp, typ, origin)
            return
        if isinstance(st, (T.SetStatement, T.ResetStatement)):
            code, typ = self.expr(st.expression)
            value = "True" if isinstance(st, T.SetStatement) else "False"
            out.add(ind, f"if {self.coerce(code, typ, BOOL)}:", origin)
            self.assign(out, ind + 1, st.variable, value, BOOL, origin)
            return
        if isinstance(st, T.IfStatement):
            code, typ = self.expr(st.if_expression)
            out.add(ind, f"if {self.coerce(code, typ, BOOL)}:", origin)
            self._body(out, ind + 1, st.statements)
            for clause in st.else_ifs or []:
                code, typ = self.expr(clause.if_expression)
                out.add(ind, f"elif {self.coerce(code, typ, BOOL)}:", (self.file, self.line(clause)))
                self._body(out, ind + 1, clause.statements)
            if st.else_clause is not None:
                out.add(ind, "else:", origin)
                self._body(out, ind + 1, st.else_clause.statements)
            return
        if isinstance(st, T.CaseStatement):
            code, typ = self.expr(st.expression)
            tmp = self.tmp()
            out.add(ind, f"{tmp} = {code}", origin)
            first = True
            for case in st.cases:
                conds = []
                for match in case.matches:
                    if isinstance(match, T.PartialSubrange) or (hasattr(match, "start") and hasattr(match, "stop")):
                        lo, _ = self.expr(match.start)
                        hi, _ = self.expr(match.stop)
                        conds.append(f"{lo} <= {tmp} <= {hi}")
                    else:
                        mc, _ = self.expr(match)
                        conds.append(f"{tmp} == {mc}")
                out.add(ind, f"{'if' if first else 'elif'} {' or '.join(conds) or 'False'}:",
                        (self.file, self.line(case)))
                first = False
                self._body(out, ind + 1, case.statements)
            if st.else_clause is not None:
                if first:
                    out.add(ind, "if True:", origin)
                else:
                    out.add(ind, "else:", origin)
                self._body(out, ind + 1, st.else_clause.statements)
            return
        if isinstance(st, T.ForStatement):
            var = self.variable(st.control)
            if var[0] in ("bit", "program", "gvl"):
                raise self.error("FOR needs an integer variable", st)
            vcode, vtype = var
            fc, ft = self.expr(st.from_)
            tc, _ = self.expr(st.to)
            step = "1"
            if st.step is not None:
                step, _ = self.expr(st.step)
            end, stp, first = self.tmp(), self.tmp(), self.tmp()
            out.add(ind, f"{vcode} = {self.coerce(fc, ft, vtype)}", origin)
            out.add(ind, f"{end} = {tc}", origin)
            out.add(ind, f"{stp} = {step}", origin)
            out.add(ind, f"{first} = True", origin)
            out.add(ind, "while True:", origin)
            out.add(ind + 1, f"if not {first}:", origin)
            out.add(ind + 2, f"{vcode} = {self.coerce(f'{vcode} + {stp}', vtype, vtype)}", origin)
            out.add(ind + 1, f"{first} = False", origin)
            out.add(ind + 1, f"if ({vcode} > {end}) if {stp} > 0 else ({vcode} < {end}):", origin)
            out.add(ind + 2, "break", origin)
            self.loop_depth += 1
            self._body(out, ind + 1, st.statements)
            self.loop_depth -= 1
            return
        if isinstance(st, T.WhileStatement):
            code, typ = self.expr(st.expression)
            out.add(ind, f"while {self.coerce(code, typ, BOOL)}:", origin)
            self.loop_depth += 1
            self._body(out, ind + 1, st.statements)
            self.loop_depth -= 1
            return
        if isinstance(st, T.RepeatStatement):
            out.add(ind, "while True:", origin)
            self.loop_depth += 1
            self._body(out, ind + 1, st.statements)
            self.loop_depth -= 1
            code, typ = self.expr(st.expression)
            out.add(ind + 1, f"if {self.coerce(code, typ, BOOL)}:", origin)
            out.add(ind + 2, "break", origin)
            return
        if isinstance(st, T.ExitStatement):
            if not self.loop_depth:
                raise self.error("EXIT outside a loop", st)
            out.add(ind, "break", origin)
            return
        if isinstance(st, T.ContinueStatement):
            if not self.loop_depth:
                raise self.error("CONTINUE outside a loop", st)
            out.add(ind, "continue", origin)
            return
        if isinstance(st, T.ReturnStatement):
            out.add(ind, f"return v_{self.pou.name}" if self.function else "return", origin)
            return
        if isinstance(st, T.NoOpStatement):
            return
        if isinstance(st, T.FunctionCallStatement):
            self._call_statement(out, ind, st, origin)
            return
        if isinstance(st, (T.LabeledStatement, T.JumpStatement)):
            raise self.error("JMP and labels are not supported", st)
        raise self.error(f"{type(st).__name__} is not supported", st)

    def _call_statement(self, out, ind, st, origin):
        name = st.name
        if isinstance(name, T.SimpleVariable):
            key = str(name.name).lower()
            if key in self.c.pous and self.c.pous[key].kind == "program" and (
                    self.pou is None or key not in self.pou.vars):
                if st.parameters:
                    raise self.error("PROGRAM calls with parameters are not supported", st)
                out.add(ind, f"P_{key}.run()", origin)
                return
            if key in self.c.pous and self.c.pous[key].kind == "function" or (
                    self.pou is not None and key not in self.pou.vars and key not in self.c.globals
                    and key.upper() not in stdlib.STANDARD_FBS):
                # a function called for its side effects (its result is dropped)
                code, _ = self._call_expr(T.FunctionCall(name=st.name, parameters=st.parameters,
                                                         dereferenced=False, meta=st.meta))
                out.add(ind, code, origin)
                return
        inst = self.variable(name)
        if inst[0] in ("bit", "program", "gvl") or not isinstance(inst[1], FBT):
            raise self.error("only function block instances and programs can be called", st)
        icode, itype = inst
        std = stdlib.STANDARD_FBS.get(itype.name.upper())
        if std is not None:
            inputs, outputs = std.INPUTS, std.OUTPUTS
            types = {k: ELEMENTARY[v] for k, v in std.TYPES.items()}
        else:
            fb = self.c.pous[itype.name]
            inputs = [n for n, v in fb.vars.items() if v.section in ("input", "in_out")]
            outputs = [n for n, v in fb.vars.items() if v.section in ("output", "in_out")]
            types = {n: v.type for n, v in fb.vars.items()}
        tmp = self.tmp()
        out.add(ind, f"{tmp} = {icode}", origin)
        positional, named, outs = self._args(st)
        for k, value in enumerate(positional):
            if k >= len(inputs):
                raise self.error("too many inputs in the call", st)
            named[inputs[k]] = value
        for key, value in named.items():
            if key not in inputs:
                raise self.error(f"'{key}' is not an input of this function block", st)
            code, typ = self.expr(value)
            out.add(ind, f"{tmp}.v_{key} = {self.coerce(code, typ, types[key])}", origin)
        out.add(ind, f"{tmp}.run()", origin)
        for p in outs:
            key = _lower(p.name.name)
            if key not in outputs:
                raise self.error(f"'{key}' is not an output of this function block", st)
            value = f"(not {tmp}.v_{key})" if p.inverted else f"{tmp}.v_{key}"
            self.assign(out, ind, p.value, value, types[key], origin)
        # VAR_IN_OUT: copy back what the block wrote
        if std is None:
            fb = self.c.pous[itype.name]
            for key, value in named.items():
                if fb.vars[key].section == "in_out":
                    self.assign(out, ind, value, f"{tmp}.v_{key}", types[key], origin)


@dataclass
class CompiledProject:
    namespace: dict
    source: str
    origin: list
    compiler: Compiler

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


def compile_files(paths) -> CompiledProject:
    """Parse and compile once per set of files (keyed by path, size and mtime); every call
    gets fresh PLC state: the generated module is executed anew."""
    paths = [Path(p) for p in paths]
    key = tuple((str(p.resolve()), p.stat().st_size, p.stat().st_mtime_ns) if p.exists()
                else (str(p), None, None) for p in paths)
    cached = _CACHE.get(key)
    if cached is None:
        compiler = Compiler()
        compiler.add_files(paths)
        source, origin = compiler.generate()
        try:
            code = compile(source, "<plc>", "exec")
        except SyntaxError as exc:  # a fault of ours, not of the ST
            file, line = origin[exc.lineno - 1] if exc.lineno and exc.lineno <= len(origin) else (None, None)
            raise PLCCompileError(f"internal compiler error: {exc.msg}", file, line) from None
        cached = (compiler, source, origin, code)
        _CACHE[key] = cached
    compiler, source, origin, code = cached
    namespace = {"STD": stdlib, "math": math}
    exec(code, namespace)
    return CompiledProject(namespace, source, origin, compiler)
