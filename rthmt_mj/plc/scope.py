"""Name resolution inside one POU: variables, members of programs, global lists and function
block instances, array elements and bits; initial values."""
from __future__ import annotations

import blark.transform as T

from . import checks, stdlib
from .errors import PLCCompileError
from .expressions import Expressions
from .model import POU, ArrayT, FBT, PtrT, RefT, Var
from .statements import Statements
from .types import ELEMENTARY, Elementary


class Scope(Expressions, Statements):
    """Name resolution and code generation inside one POU."""

    def __init__(self, compiler, pou: POU | None, file: str, function: bool = False):
        self.c = compiler
        self.pou = pou
        self.file = file
        self.function = function
        self.unit = pou.unit if pou else None
        self.loop_depth = 0
        self.fb = pou if pou is not None and pou.kind == "function_block" else None

    # -------------------------------------------------------------- helpers
    def line(self, node) -> int | None:
        meta = getattr(node, "meta", None)
        ln = getattr(meta, "line", None) if meta is not None else None
        return self.unit.file_line(ln) if self.unit else ln

    def error(self, message: str, node=None) -> PLCCompileError:
        if node is None:  # no node of its own (a missing part): the statement's line
            node = getattr(self, "cur_node", None)
            if node is None:
                return PLCCompileError(message, self.file)
        meta = getattr(node, "meta", None)
        column = getattr(meta, "column", None) if meta is not None else None
        line = self.line(node)
        if line is None and getattr(self, "cur_node", None) is not None:  # the statement's
            node = self.cur_node
            line, column = self.line(node), getattr(getattr(node, "meta", None), "column", None)
        return PLCCompileError(message, self.file, line, column)

    def warn(self, code: str, message: str, node=None) -> None:
        """One of TwinCAT's warnings at the node (the compiler collects them; --strict makes
        them errors)."""
        err = self.error(message, node)
        self.c.warn(code, message, err.file, err.line, err.column)

    def tmp(self) -> str:
        self.c._tmp += 1
        return f"_t{self.c._tmp}"

    def default_code(self, typ) -> str:
        if isinstance(typ, Elementary):
            return {"bool": "False", "real": "0.0", "string": "''"}.get(typ.kind, "0")
        if isinstance(typ, ArrayT):
            return f"[{self.default_code(typ.elem)} for _ in range({typ.hi - typ.lo + 1})]"
        if isinstance(typ, (RefT, PtrT)):
            return "STD.UNBOUND"  # a null reference until REF= / ADR binds it
        if isinstance(typ, FBT):
            if typ.name.upper() in stdlib.STANDARD_FBS:
                return f"STD.FB_{typ.name.upper()}()"
            if self.c.pous.get(typ.name) is not None and self.c.pous[typ.name].kind == "interface":
                return "None"  # an interface variable: null until a block instance is assigned
            return f"PB_{typ.name}()"
        raise self.error(f"no default for {typ}")

    def initial(self, var: Var) -> str:
        if var.section == "in_out":
            return "STD.UNBOUND"  # until the first call passes a reference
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
                        values.extend([self.coerce(code, t, var.type.elem, node=el.element)] * count)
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
        return self.coerce(code, t, var.type, node=var.init)  # the error names the line

    # -------------------------------------------------------------- names
    def lookup(self, name: str, node, write: bool = False):
        """Resolve an unqualified name: (code, type) or ('program'|'gvl', name)."""
        key = name.lower()
        if self.pou is not None:
            if self.function and (key == self.pou.name or key == self.pou.prop):
                return f"v_{self.pou.name}", self.pou.return_type
            var = self.pou.vars.get(key)
            if var is not None:
                self._check_constant(var, name, node, write)
                code = f"v_{key}" if self.function else f"self.v_{key}"
                if var.section == "in_out":
                    code += ".v"  # through the reference the caller passed
                if isinstance(var.type, RefT) and not getattr(self, "raw_ref", False):
                    return code + ".v", var.type.elem
                return code, var.type
        fb = self.fb
        if fb is not None and fb is not self.pou:  # inside a METHOD: the block's variables
            var = fb.vars.get(key)
            if var is not None:
                self._check_constant(var, name, node, write)
                return f"self.v_{key}" + (".v" if var.section == "in_out" else ""), var.type
        if fb is not None and key in fb.properties:  # the block's own PROPERTY
            return self.property_access("self", fb, key, name, node, write)
        if key == "this" and fb is not None:
            return ("this", fb.name)
        owner_block = self.c.pous.get(self.pou.owner) if self.pou is not None and \
            self.pou.owner else self.pou
        if key == "super" and owner_block is not None and owner_block.extends:
            return ("super", owner_block.extends)
        var = self.c.globals.get(key)
        if var is not None:
            gvl = self.c.global_gvl.get(key)
            if gvl in self.c.qualified_only:
                shown = self.c.gvl_display.get(gvl, gvl)
                raise self.error(f"'{name}' is in the global list {shown}, which has "
                                 f"{{attribute 'qualified_only'}}: write {shown}.{name}", node)
            self._check_constant(var, name, node, write)
            return f"G.v_{key}", var.type
        if key in self.c.pous and self.c.pous[key].kind == "program":
            return ("program", key)
        if key in self.c.enums:
            return ("enum", key)
        for ename, (base, values) in self.c.enums.items():  # an unqualified ENUM value
            if key in values:
                if write:
                    raise self.error(f"'{name}' is a value of ENUM "
                                     f"{self.c.pous.get(ename, None) or ename} and cannot be "
                                     "written", node)
                return str(values[key]), base
        if key in self.c.gvls or key == "gvl":
            return ("gvl", key)
        raise self.error(f"unknown name '{name}'", node)

    def _check_constant(self, var, name, node, write):
        if write and var.constant:
            raise self.error(f"'{name}' is a VAR CONSTANT and cannot be written", node)

    def address_of(self, node):
        """The variable whose address ADR, REF= or a VAR_IN_OUT argument takes."""
        self.addressing = True
        try:
            return self.variable(node, write=True)
        finally:
            self.addressing = False

    def property_access(self, code, fb, key, shown, node, write):
        """A PROPERTY: read calls its GET; a write is ('prop_set', instance, SET) for the
        assignment to call."""
        if getattr(self, "addressing", False):
            raise self.error(f"PROPERTY '{shown}' has no address (ADR, REF= and VAR_IN_OUT "
                             "need a variable)", node)
        acc = fb.methods.get(("set__" if write else "get__") + key)
        if acc is None:
            raise self.error(f"PROPERTY '{shown}' of {fb.display} has no "
                             f"{'SET' if write else 'GET'}", node)
        if write:
            return ("prop_set", code, acc)
        return f"{code}.m_{acc.name}()", acc.return_type

    def member(self, base, field_name: str, node, write: bool = False, path: str = ""):
        if base[0] == "prop_set":
            raise self.error(f"a PROPERTY ('{path}') can only be assigned whole", node)
        code, typ = base
        key = field_name.lower()
        shown = f"{path}.{field_name}" if path else field_name
        if code == "program":
            prog = self.c.pous[typ]
            var = prog.vars.get(key)
            if var is None:
                raise self.error(f"program '{prog.display}' has no variable '{field_name}'", node)
            own = self.pou is not None and self.pou.name == prog.name
            if write and not own and var.section not in checks.PROGRAM_WRITABLE:
                raise self.error(
                    f"cannot write '{shown}' from {self._who()}: it is a "
                    f"{checks.SECTION_NAMES[var.section]} of PROGRAM {prog.display}, and only "
                    "its VAR_INPUT can be written from another POU (move shared state to a "
                    "global list or an input)", node)
            if not write and not own and var.section not in ("input", "output"):
                self.warn("SA0102", f"access from outside to the local variable '{shown}' "
                          f"({checks.SECTION_NAMES[var.section]} of PROGRAM {prog.display}) in "
                          f"{self._who()}: move it to a global list or a VAR_OUTPUT", node)
            self._check_constant(var, shown, node, write)
            return f"P_{typ}.v_{key}", var.type
        if code == "this":
            var = self.c.pous[typ].vars.get(key)
            if var is None and key in self.c.pous[typ].properties:
                return self.property_access("self", self.c.pous[typ], key, shown, node, write)
            if var is None:
                raise self.error(f"'{self.c.pous[typ].display}' has no variable "
                                 f"'{field_name}'", node)
            self._check_constant(var, shown, node, write)
            return f"self.v_{key}" + (".v" if var.section == "in_out" else ""), var.type
        if code == "enum":
            base, values = self.c.enums[typ]
            if key not in values:
                raise self.error(f"ENUM '{path}' has no value '{field_name}'", node)
            if write:
                raise self.error(f"'{shown}' is an ENUM value and cannot be written", node)
            return str(values[key]), base
        if code == "gvl":
            if key not in self.c.gvls.get(typ, self.c.globals):
                shown_gvl = self.c.gvl_display.get(typ, path or typ)
                raise self.error(f"global list '{shown_gvl}' has no variable '{field_name}'", node)
            self._check_constant(self.c.globals[key], shown, node, write)
            return f"G.v_{key}", self.c.globals[key].type
        if isinstance(typ, FBT):
            std = stdlib.STANDARD_FBS.get(typ.name.upper())
            if std is not None:
                if key not in std.TYPES:
                    raise self.error(f"{typ.name.upper()} has no member '{field_name}'", node)
                if write and key not in std.INPUTS:
                    raise self.error(f"cannot write '{shown}': it is an output of "
                                     f"{typ.name.upper()}, not an input", node)
                return f"{code}.v_{key}", ELEMENTARY[std.TYPES[key]]
            fb = self.c.pous[typ.name]
            var = fb.vars.get(key)
            if var is None and key in fb.properties:
                return self.property_access(code, fb, key, shown, node, write)
            if var is None:
                raise self.error(f"'{fb.display}' has no member '{field_name}'", node)
            if fb.kind == "struct":
                return f"{code}.v_{key}", var.type
            if var.section not in checks.FB_READABLE:
                raise self.error(
                    f"cannot access '{shown}' from outside: it is a "
                    f"{checks.SECTION_NAMES[var.section]} of FUNCTION_BLOCK {fb.display} "
                    "(only its VAR_INPUT and VAR_OUTPUT are visible outside; TwinCAT's static "
                    "analysis flags such a read as SA0102, a write is a compile error)", node)
            if write and var.section not in checks.FB_WRITABLE:
                raise self.error(f"cannot write '{shown}': it is a VAR_OUTPUT of "
                                 f"FUNCTION_BLOCK {fb.display}, not an input", node)
            return f"{code}.v_{key}", var.type
        raise self.error(f"'{field_name}' selected from a value that has no members", node)

    def _who(self) -> str:
        if self.pou is None:
            return "a global list"
        kind = {"program": "PROGRAM", "function_block": "FUNCTION_BLOCK",
                "function": "FUNCTION"}[self.pou.kind]
        return f"{kind} {self.pou.display}"

    def deref(self, res, node):
        """p^: the variable a POINTER points to."""
        if res[0] in ("this", "super"):
            return res
        code, typ = res
        if not isinstance(typ, PtrT):
            raise self.error(f"'^' needs a POINTER, not {typ}", node)
        return f"{code}.v", typ.elem

    def variable(self, node, write: bool = False, elements=None):
        """(code, type) of a variable reference; bit access returns ('bit', code, type, n).
        ``elements``: the selectors to follow (default all of the node's)."""
        if isinstance(node, T.SimpleVariable):
            res = self.lookup(str(node.name), node, write and not node.dereferenced)
            return self.deref(res, node) if node.dereferenced else res
        if isinstance(node, T.MultiElementVariable):
            path = str(node.name.name)
            elements = node.elements if elements is None else elements
            base = self.lookup(path, node, write and not elements)
            if node.name.dereferenced:
                base = self.deref(base, node)
            for k, el in enumerate(elements):
                if isinstance(el, T.FieldSelector):
                    fld = el.field
                    if isinstance(fld, T.SimpleVariable):
                        base = self.member(base, str(fld.name), node, write, path)
                        path = f"{path}.{fld.name}"
                        continue
                    # bit access: w.3
                    code, typ = base
                    if not (isinstance(typ, Elementary) and typ.is_integer):
                        raise self.error("bit access on a value that is not an integer", node)
                    bit = int(str(fld))
                    if bit >= typ.bits:
                        raise self.error(f"bit {bit} outside a {typ.bits}-bit {typ.name}", node)
                    if k != len(elements) - 1:
                        raise self.error("selection after a bit access", node)
                    return ("bit", code, typ, bit)
                if isinstance(el, T.SubscriptList):
                    code, typ = base
                    for sub_node in el.subscripts:  # a[i, j] is a[i][j]
                        if not isinstance(typ, ArrayT):
                            raise self.error("index on a value that is not an array "
                                             "(or more indices than dimensions)", node)
                        icode, itype = self.expr(sub_node)
                        if not (isinstance(itype, Elementary) and itype.is_integer
                                and itype.kind != "time"):
                            raise self.error(f"an array index must be an integer, not {itype}",
                                             sub_node)
                        code, typ = f"{code}[STD.index({icode}, {typ.lo}, {typ.hi})]", typ.elem
                    base = (code, typ)
                    continue
                raise self.error(f"{type(el).__name__} is not supported", node)
            return base
        raise self.error(f"{type(node).__name__} is not a variable", node)
