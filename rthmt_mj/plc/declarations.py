"""Declarations: collect the POUs, global lists and their variables from the parsed units, with
their types resolved (elementary, arrays, function block instances)."""
from __future__ import annotations

from pathlib import Path

import blark.transform as T

from . import checks, oop
from .errors import PLCCompileError, PLCWarning
from .keywords import keyword_error, keyword_warning
from .frontend import Unit, parse_file
from .model import POU, ArrayT, FBT, PtrT, RefT, Var, _int_literal, _lower
from .types import ELEMENTARY, Elementary, string_type

# The twin keeps arrays as Python lists (~8 bytes an element and its initial value made at
# start-up): 1 000 000 elements is ~10 MB and ~50 ms to create. A PLC of this rig uses 17.
MAX_ARRAY_ELEMENTS = 1_000_000


class Compiler:
    def __init__(self):
        self.pous: dict[str, POU] = {}
        self.globals: dict[str, Var] = {}
        self.gvls: dict[str, set[str]] = {}
        self.global_file: dict[str, str] = {}
        self.global_gvl: dict[str, str] = {}  # global -> its list (lowercase)
        self.gvl_display: dict[str, str] = {}  # list name as written
        self.qualified_only: set[str] = set()  # lists with {attribute 'qualified_only'}
        self.files: list[str] = []
        self.types: dict[str, object] = {}  # TYPE name -> its type (struct: FBT)
        self.enums: dict[str, tuple] = {}  # ENUM name -> (base type, {value: int})
        self.enum_display: dict[tuple, str] = {}
        self._last_fb: dict[str, str] = {}  # file -> its last FUNCTION_BLOCK (for METHODs)
        self._last_pou: dict[str, str] = {}  # file -> its last POU (for ACTIONs)
        self._tmp = 0
        self.warnings: list[PLCWarning] = []  # TwinCAT's warnings, in source order

    def warn(self, code: str, message: str, file: str | None, line: int | None,
             column: int | None = None) -> None:
        w = PLCWarning(code, message, file, line, column)
        if w not in self.warnings:
            self.warnings.append(w)

    def check_name(self, name, what: str, unit: Unit, line: int | None) -> None:
        """A declared identifier that TwinCAT refuses (a keyword) or warns about (C0543)."""
        column = getattr(name, "column", None)
        if getattr(name, "line", None) is not None and unit is not None:
            line = unit.file_line(name.line)
        why = keyword_error(str(name), what)
        if why:
            raise PLCCompileError(why, unit.file, line, column)
        note = keyword_warning(str(name))
        if note:
            code, _, message = note.partition(": ")
            self.warn(code, message, unit.file, line, column)

    # ------------------------------------------------------------------ collection
    def add_files(self, paths) -> None:
        pending_impl = []
        units = [unit for path in paths for unit in parse_file(path)]
        for unit in units:  # types first: declarations may use them in any file order
            if isinstance(unit.item, T.DataTypeDeclaration):
                self._add_type(unit.item, unit)
        for unit in units:
            item = unit.item
            if isinstance(item, T.DataTypeDeclaration):
                continue
            if isinstance(item, T.GlobalVariableDeclarations):
                name = str(item.name) if item.name else Path(unit.file).stem
                self._add_gvl(name, item, unit)
            elif isinstance(item, (T.Program, T.FunctionBlock, T.Function)):
                self._add_pou(item, unit)
            elif isinstance(item, T.StatementList):
                pending_impl.append(unit)
            elif isinstance(item, T.Method):
                self._add_method(item, unit)
            elif isinstance(item, T.Property):
                oop.add_property(self, item, unit)
            elif isinstance(item, T.Interface):
                oop.add_interface(self, item, unit)
            elif isinstance(item, T.Action):  # in a .st file: of the block before it
                oop.add_action(self, str(item.name), self._last_pou.get(unit.file), item.body,
                               item, unit, unit.file_line(item.meta.line))
            else:
                raise PLCCompileError(f"{type(item).__name__} is not supported",
                                      unit.file, unit.file_line(getattr(item.meta, "line", None)))
        for unit in pending_impl:
            owner = (unit.identifier or "").split("/")[0].lower()
            target = self.pous.get(owner)
            if target is None and "." in owner:  # FB.Method/implementation of a .TcPOU
                fb, _, method = owner.partition(".")
                if method.count(".") == 1 and method.split(".")[1] in oop.ACCESSORS:
                    method = oop.accessor_key(*method.split("."))  # FB.Prop.Get
                target = self.pous[fb].methods.get(method) if fb in self.pous else None
                if target is None and "/" not in (unit.identifier or "") and fb in self.pous:
                    # an <Action> of a .TcPOU: an implementation only, named FB.Action
                    name = unit.identifier.split(".", 1)[1]
                    oop.add_action(self, name, fb, unit.item, unit.item, unit, unit.file_line(
                        getattr(unit.item.meta, "line", None)))
                    continue
            if target is None:
                raise PLCCompileError("implementation without a declaration", unit.file)
            target.body = list(unit.item.statements)
            target.body_unit = unit
        self._resolve_inheritance()
        oop.check_implements(self)

    def _resolve_inheritance(self) -> None:
        """EXTENDS: a derived block has its base's variables (first) and methods (its own
        override them: methods are virtual, as in TwinCAT); SUPER^() runs the base's body."""
        done: set[str] = set()

        def resolve(pou, chain=()):
            if pou.name in done or not pou.extends:
                done.add(pou.name)
                return
            if pou.name in chain:
                raise PLCCompileError(f"FUNCTION_BLOCK {pou.display} extends itself",
                                      pou.file, pou.unit.file_line(pou.decl.meta.line))
            base = self.pous.get(pou.extends)
            if base is None or base.kind != "function_block":
                raise PLCCompileError(f"FUNCTION_BLOCK {pou.display} extends "
                                      f"'{pou.decl.extends.interfaces[0]}', which is not a "
                                      "function block", pou.file,
                                      pou.unit.file_line(pou.decl.meta.line))
            resolve(base, chain + (pou.name,))
            for key, var in pou.vars.items():
                if key in base.vars:
                    raise PLCCompileError(f"'{var.display}' is declared in {base.display} "
                                          f"already", pou.file, var.line)
            pou.vars = {**base.vars, **pou.vars}
            pou.methods = {**base.methods, **pou.methods}
            pou.properties = {**base.properties, **pou.properties}
            done.add(pou.name)

        for pou in list(self.pous.values()):
            if pou.kind == "function_block":
                resolve(pou)

    def _add_type(self, item, unit: Unit) -> None:
        """TYPE ... END_TYPE: a STRUCT (kept as a POU of kind 'struct': a class of members),
        an ENUM (its values are constants of its base type, default INT), an ALIAS or a
        subrange (the base type; TwinCAT checks subranges only with CheckRange functions)."""
        decl = item.declaration
        line = unit.file_line(item.meta.line)
        name = str(decl.name)
        key = name.lower()
        self.check_name(decl.name, "a type name", unit, line)
        if key in self.types or key in self.pous:
            raise PLCCompileError(f"type '{name}' is defined twice", unit.file, line)
        if isinstance(decl, T.StructureTypeDeclaration):
            if decl.extends or decl.indirection:
                raise PLCCompileError("STRUCT EXTENDS and pointers are not supported", unit.file,
                                      line)
            pou = POU("struct", key, name, unit.file, unit, decl)
            for el in decl.declarations:
                typ, value = self._init_type(el.init, unit, unit.file_line(el.meta.line))
                for dv in el.variables:
                    self.check_name(dv.variable.name, "a member name", unit,
                                    unit.file_line(el.meta.line))
                    var = Var(_lower(dv.variable.name), str(dv.variable.name), typ, value, "var",
                              None, unit.file_line(el.meta.line))
                    if var.name in pou.vars:
                        raise PLCCompileError(f"member '{var.display}' is declared twice",
                                              unit.file, var.line)
                    pou.vars[var.name] = var
            self.pous[key] = pou
            self.types[key] = FBT(key, name)
        elif isinstance(decl, T.EnumeratedTypeDeclaration):
            spec = decl.init.spec
            base = ELEMENTARY["INT"]
            if getattr(spec, "type_name", None):
                base = self._type_name(spec.type_name, unit, line)
                if not (isinstance(base, Elementary) and base.is_integer):
                    raise PLCCompileError(f"the base type of ENUM {name} must be an integer",
                                          unit.file, line)
            values, nxt = {}, 0
            for v in spec.values:
                if v.value is not None:
                    nxt = self._const_int(v.value, unit, line)
                values[str(v.name).lower()] = nxt
                self.enum_display[(key, str(v.name).lower())] = str(v.name)
                nxt += 1
            self.enums[key] = (base, values)
            self.types[key] = base
        elif isinstance(decl, (T.SimpleTypeDeclaration, T.SubrangeTypeDeclaration)):
            init = decl.init
            if isinstance(decl, T.SubrangeTypeDeclaration):
                self.types[key] = self._type_name(init.spec.type_name, unit, line)
            else:
                if decl.extends:
                    raise PLCCompileError("EXTENDS of a simple type is not supported", unit.file,
                                          line)
                self.types[key] = self._init_type(init, unit, line)[0]
        else:
            raise PLCCompileError(f"TYPE {name}: {type(decl).__name__} is not supported "
                                  "(STRUCT, ENUM, ALIAS and subranges are)", unit.file, line)

    def _add_gvl(self, name: str, item, unit: Unit) -> None:
        self.check_name(item.name if item.name else name, "a global list's name", unit,
                        unit.file_line(item.meta.line))
        names = self.gvls.setdefault(name.lower(), set())
        self.gvl_display[name.lower()] = name
        if checks.qualified_only(item):
            self.qualified_only.add(name.lower())
        constant = bool(item.attrs) and "constant" in str(item.attrs).lower()
        for decl in item.items:
            for var in self._declare(decl, "global", unit):
                var.constant = constant
                self.global_gvl[var.name] = name.lower()
                if var.name in self.globals:
                    raise PLCCompileError(f"global '{var.display}' is declared twice", unit.file,
                                          var.line)
                self.globals[var.name] = var
                self.global_file[var.name] = unit.file
                names.add(var.name)

    def _add_method(self, item, unit: Unit) -> None:
        """A METHOD: of the FUNCTION_BLOCK its .TcPOU names (FB.Method), or in a .st file of the
        block before it (blark writes methods after END_FUNCTION_BLOCK)."""
        line = unit.file_line(item.meta.line)
        ident = (unit.identifier or "").split("/")[0]
        owner = ident.split(".")[0].lower() if "." in ident else self._last_fb.get(unit.file)
        if owner is None or owner not in self.pous or \
                self.pous[owner].kind not in ("function_block", "interface"):
            raise PLCCompileError(f"METHOD {item.name} follows no FUNCTION_BLOCK", unit.file,
                                  line)
        if item.access is not None and "abstract" in str(item.access).lower():
            raise PLCCompileError("ABSTRACT methods are not supported", unit.file, line)
        self._add_pou(item, unit, owner=owner)

    def _add_pou(self, item, unit: Unit, owner: str | None = None, kind: str | None = None,
                 name: str | None = None) -> None:
        kind = kind or {T.Program: "program", T.FunctionBlock: "function_block",
                        T.Function: "function", T.Method: "method"}[type(item)]
        line = unit.file_line(item.meta.line)
        name = name or _lower(item.name)
        fb = self.pous[owner] if owner else None
        if (name in fb.methods) if fb else (name in self.pous):
            raise PLCCompileError(f"POU '{item.name}' is defined twice", unit.file, line)
        if kind != "method" or owner is None or "__" not in name:  # not a PROPERTY accessor
            self.check_name(item.name, f"a {kind.replace('_', ' ')} name", unit, line)
        pou = POU(kind, name, str(item.name), unit.file, unit, item, owner=owner)
        if kind == "function_block" and item.extends:
            pou.extends = str(item.extends.interfaces[0]).lower()
        if kind == "function_block" and item.implements:
            pou.implements = [str(i).lower() for i in item.implements.interfaces]
        sections = {T.VariableDeclarations: "var", T.InputDeclarations: "input",
                    T.OutputDeclarations: "output", T.InputOutputDeclarations: "in_out",
                    T.TemporaryVariableDeclarations: "temp", T.StaticDeclarations: "stat",
                    T.IncompleteLocatedVariableDeclarations: "var",
                    T.FunctionVariableDeclarations: "var",
                    T.LocatedVariableDeclarations: "var"}
        for block in item.declarations:
            section = sections.get(type(block))
            if section is None:
                raise PLCCompileError(f"{type(block).__name__} is not supported", unit.file,
                                      unit.file_line(block.meta.line))
            attrs = str(getattr(block, "attrs", None) or "").lower()
            if "persistent" in attrs or "retain" in attrs:
                pass  # kept across a restart on the PLC; the twin never restarts mid-run
            for decl in block.items:
                for var in self._declare(decl, section, unit):
                    var.constant = "constant" in attrs
                    if var.name in pou.vars:
                        raise PLCCompileError(f"variable '{var.display}' is declared twice",
                                              unit.file, var.line)
                    pou.vars[var.name] = var
        if kind in ("function", "method") and item.return_type is not None:
            rt = item.return_type
            pou.return_type = (self._init_type(rt, unit, line)[0]
                               if isinstance(rt, T.TypeInitialization)
                               else self._type_of_spec(rt, unit, line))
        if item.body is not None:
            pou.body = list(item.body.statements)
            pou.body_unit = unit
        if fb is not None:
            fb.methods[name] = pou
            return
        if kind == "function_block":
            self._last_fb[unit.file] = name
        self._last_pou[unit.file] = name
        self.pous[name] = pou

    def _declare(self, decl, section: str, unit: Unit) -> list[Var]:
        line = unit.file_line(decl.meta.line)
        if isinstance(decl, T.IncompleteLocatedVariableDeclaration):
            init = decl.init
            if isinstance(init, T.SimpleSpecification):
                typ, value = self._type_of_spec(init, unit, line), None
            else:
                typ, value = self._init_type(init, unit, line)
            loc = str(getattr(decl.location, "value", decl.location))
            self.check_name(decl.name.name, "a variable name", unit, line)
            return [Var(_lower(decl.name.name), str(decl.name.name), typ, value, section, loc,
                        line)]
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
                self.check_name(name, "a variable name", unit, line)
                out.append(Var(_lower(name), str(name), typ, value, section, loc, line))
            return out
        if isinstance(decl, T.ArrayVariableInitDeclaration):
            typ, value = self._init_type(decl.init, unit, line)
            for dv in decl.variables:
                self.check_name(dv.variable.name, "a variable name", unit, line)
            return [Var(_lower(dv.variable.name), str(dv.variable.name), typ, value, section,
                        None, line) for dv in decl.variables]
        if isinstance(decl, (T.FunctionBlockNameDeclaration,)):
            typ = FBT(_lower(decl.spec), str(decl.spec))
            for v in decl.variables:
                self.check_name(v, "a variable name", unit, line)
            return [Var(_lower(v), str(v), typ, None, section, None, line) for v in decl.variables]
        raise PLCCompileError(f"declaration form {type(decl).__name__} is not supported",
                              unit.file, line)

    def _init_type(self, init, unit, line):
        if isinstance(init, T.TypeInitialization):
            return self._type_of_spec(init.spec, unit, line), init.value
        if isinstance(init, T.ArrayTypeInitialization):
            return self._type_of_spec(init.spec, unit, line), init.value
        if isinstance(init, T.StringTypeInitialization):
            return self._string_spec(init.spec, unit, line), getattr(init, "value", None)
        raise PLCCompileError(f"initialization form {type(init).__name__} is not supported",
                              unit.file, line)

    def _type_of_spec(self, spec, unit, line):
        if isinstance(spec, T.IndirectSimpleSpecification) and spec.indirection is not None:
            ind = spec.indirection
            inner = self._type_of_spec(spec.type, unit, line)
            if getattr(ind, "reference", False) and not ind.pointer_depth:
                return RefT(inner)
            if ind.pointer_depth == 1 and not getattr(ind, "reference", False):
                return PtrT(inner)
            raise PLCCompileError("pointers to pointers and references to pointers are not "
                                  "supported", unit.file, line)
        if isinstance(spec, T.SimpleSpecification):
            if isinstance(spec.type, T.StringTypeSpecification):
                return self._string_spec(spec.type, unit, line)
            return self._type_name(spec.type, unit, line)
        if isinstance(spec, T.ArraySpecification):
            typ = self._type_name(spec.type.type_name, unit, line)
            total = 1
            bounds = []
            for sub in spec.subranges:
                if not isinstance(sub, T.PartialSubrange):
                    raise PLCCompileError("open array bounds are not supported", unit.file, line)
                lo = self._const_int(sub.start, unit, line)
                hi = self._const_int(sub.stop, unit, line)
                if hi < lo:
                    raise PLCCompileError(f"array bounds [{lo}..{hi}] are empty", unit.file,
                                          line)
                total *= hi - lo + 1
                bounds.append((lo, hi))
            if total > MAX_ARRAY_ELEMENTS:
                raise PLCCompileError(f"array of {total} elements: the twin's bound is "
                                      f"{MAX_ARRAY_ELEMENTS} per array", unit.file, line)
            for lo, hi in reversed(bounds):  # ARRAY[a, b] OF X = ARRAY[a] OF ARRAY[b] OF X
                typ = ArrayT(typ, lo, hi)
            return typ
        if isinstance(spec, T.StringTypeSpecification):
            return self._string_spec(spec, unit, line)
        if isinstance(spec, (str, )) or hasattr(spec, "type"):
            return self._type_name(getattr(spec, "type", spec), unit, line)
        raise PLCCompileError(f"type specification {type(spec).__name__} is not supported",
                              unit.file, line)

    def _string_spec(self, spec, unit, line):
        """STRING, STRING(n) or STRING[n] (n an integer literal, at least 1)."""
        if str(getattr(spec, "type_name", "STRING")).upper() != "STRING":
            raise PLCCompileError(f"{spec.type_name} is not supported (STRING is)", unit.file,
                                  line)
        size = getattr(spec, "length", None)
        if size is None:
            return ELEMENTARY["STRING"]
        node = size.length
        node = getattr(node, "expr", None) or getattr(node, "expression", None) or node
        n = self._const_int(node, unit, line)
        if n < 1:
            raise PLCCompileError(f"STRING({n}): a STRING holds at least 1 character",
                                  unit.file, line)
        return string_type(n)

    def _type_name(self, name, unit, line):
        text = str(getattr(name, "type_name", name))
        up = text.upper()
        if up in ELEMENTARY:
            return ELEMENTARY[up]
        if up in ("POINTER", "REFERENCE") or up.startswith("POINTER") or up.startswith("REFERENCE"):
            raise PLCCompileError("POINTER and REFERENCE are not supported", unit.file, line)
        if text.lower() in self.types:
            return self.types[text.lower()]
        return FBT(text.lower(), text)

    def _const_int(self, node, unit, line) -> int:
        if isinstance(node, T.Integer):
            return _int_literal(node.value, 10)
        if isinstance(node, T.UnaryOperation) and str(node.op) == "-":
            return -self._const_int(node.expr, unit, line)
        raise PLCCompileError("array bounds must be integer literals", unit.file, line)
