"""Calls: of FUNCTIONs, of METHODs (inst.M(), THIS^.M(), SUPER^.M()), of the standard
functions (conversions, math, selection, shifts) and ADR/REF/__ISVALIDREF (a mixin of Scope)."""
from __future__ import annotations

import re

import blark.transform as T

from . import checks
from .model import DINT, FBT, LREAL, REAL, BOOL, PtrT, RefT, _lower
from .types import (ANY_INT, ANY_REAL, ELEMENTARY, STRING_FUNCTION_LENGTH, Elementary,
                    string_type)


_UNSIGNED = {"SINT": "BYTE", "INT": "WORD", "DINT": "DWORD", "LINT": "LWORD"}


# Tc2_Standard's string functions: (argument kinds: s a STRING, i an integer), result type
STRING_FUNCTIONS = {"LEN": ("s", "INT"), "LEFT": ("si", "S"), "RIGHT": ("si", "S"),
                    "MID": ("sii", "S"), "CONCAT": ("ss", "S"), "INSERT": ("ssi", "S"),
                    "DELETE": ("sii", "S"), "REPLACE": ("ssii", "S"), "FIND": ("ss", "INT")}


class Calls:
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

    def method_target(self, name_node):
        """(instance code, METHOD pou) if ``name_node`` names a METHOD (inst.M, THIS^.M, or
        M inside its own block), else None."""
        if isinstance(name_node, T.SimpleVariable):
            fb = getattr(self, "fb", None)
            key = str(name_node.name).lower()
            if fb is not None and key in fb.methods and (self.pou is None or
                                                         key not in self.pou.vars):
                return "self", fb.methods[key], "m_"
            return None
        if not (isinstance(name_node, T.MultiElementVariable) and name_node.elements
                and isinstance(name_node.elements[-1], T.FieldSelector)
                and isinstance(name_node.elements[-1].field, T.SimpleVariable)):
            return None
        mname = str(name_node.elements[-1].field.name).lower()
        base = self.variable(name_node, elements=name_node.elements[:-1])
        if base[0] == "super":
            fb = self.c.pous[base[1]]
            if mname not in fb.methods:
                return None
            return "self", fb.methods[mname], f"sm_{fb.name}_"
        if base[0] == "this":
            fb = self.c.pous[base[1]]
            code = "self"
        elif isinstance(base[1], FBT) and base[1].name in self.c.pous:
            fb, code = self.c.pous[base[1].name], base[0]
        else:
            return None
        if mname not in fb.methods:
            return None
        return code, fb.methods[mname], "m_"

    def _call_expr(self, node):
        target = self.method_target(node.name)
        if target is not None:
            code, m, prefix = target
            positional, named, outputs = self._args(node)
            if outputs:
                raise self.error("output assignments (=>) in a method call are not supported",
                                 node)
            return (f"{code}.{prefix}{m.name}({', '.join(self._call_args(m, positional, named, node))})",
                    m.return_type)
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
            return f"F_{key}({', '.join(self._call_args(fn, positional, named, node))})", \
                fn.return_type
        if named:
            positional = positional + list(named.values())
        return self._std_call(up, positional, node)

    def _call_args(self, fn, positional, named, node) -> list[str]:
        """The keyword arguments of a call of a FUNCTION or METHOD, converted to its inputs."""
        named = dict(named)
        if True:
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
            return args

    def _string_call(self, up: str, codes, node):
        """LEN, LEFT, RIGHT, MID, CONCAT, INSERT, DELETE, REPLACE, FIND (plc/strings.py)."""
        kinds, result = STRING_FUNCTIONS[up]
        if len(codes) != len(kinds):
            raise self.error(f"{up} takes {len(kinds)} arguments", node)
        args = []
        for k, ((code, t), kind) in enumerate(zip(codes, kinds)):
            if kind == "s" and not (isinstance(t, Elementary) and t.kind == "string"):
                raise self.error(f"{up} needs a STRING as argument {k + 1}, not {t}", node)
            if kind == "i" and not (isinstance(t, Elementary) and t.is_integer
                                    and t.kind != "time"):
                raise self.error(f"{up} needs an integer as argument {k + 1}, not {t}", node)
            args.append(code)
        rtype = ELEMENTARY["INT"] if result == "INT" else string_type(STRING_FUNCTION_LENGTH)
        return f"STD.s_{up.lower()}({', '.join(args)})", rtype

    def _ref_call(self, up: str, args, node):
        if up in ("ADR", "REF"):  # a safe pointer: to a whole variable or an array element
            if len(args) != 1 or not isinstance(args[0], (T.SimpleVariable,
                                                           T.MultiElementVariable)):
                raise self.error(f"{up} takes one variable", node)
            res = self.address_of(args[0])
            if res[0] in ("bit", "program", "gvl", "enum", "this", "super"):
                raise self.error(f"{up} of this is not supported", node)
            return self.reference(args[0], res[1]), PtrT(res[1])
        if up == "__ISVALIDREF":
            if len(args) != 1 or not isinstance(args[0], T.SimpleVariable):
                raise self.error("__ISVALIDREF takes one REFERENCE variable", node)
            self.raw_ref = True
            try:
                res = self.variable(args[0])
            finally:
                self.raw_ref = False
            if not isinstance(res[1], RefT):
                raise self.error("__ISVALIDREF needs a REFERENCE TO variable", node)
            return f"({res[0]} is not STD.UNBOUND)", BOOL
        raise self.error(f"unknown function '{up}'", node)

    def _std_call(self, up: str, args, node):
        if up in ("ADR", "REF", "__ISVALIDREF"):
            return self._ref_call(up, args, node)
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
            if isinstance(ts[0], Elementary) and ts[0].kind == "string" and \
                    ttype.kind != "string":  # STRING_TO_<type>: the text as a literal
                code = f"STD.string_to({c[0]}, {ttype.name!r})"
                if ttype.kind == "bool":
                    return code, BOOL
                return self.coerce(code, ANY_REAL if ttype.is_real else ANY_INT, ttype,
                                   explicit=True), ttype
            if ttype.kind == "bool":
                return f"({c[0]} != 0)", BOOL
            return self.coerce(c[0], ts[0], ttype, explicit=True), ttype
        if up in STRING_FUNCTIONS:
            return self._string_call(up, codes, node)
        if up in ("TRUNC", "TRUNC_INT"):
            need(1)
            t = DINT if up == "TRUNC" else ELEMENTARY["INT"]
            return self.coerce(f"STD.trunc({c[0]})", ANY_INT, t), t
        numeric = {"SIN", "COS", "TAN", "ASIN", "ACOS", "ATAN", "EXP", "SQRT", "LN", "LOG",
                   "ATAN2", "EXPT", "ABS", "MIN", "MAX", "LIMIT", "TRUNC", "TRUNC_INT"}
        if up in numeric:
            for k, t in enumerate(ts):
                if not checks.is_number(t) and not (up in ("MIN", "MAX", "LIMIT")
                                                    and isinstance(t, Elementary)
                                                    and t.kind == "time"):
                    raise self.error(f"{up} needs a number as argument {k + 1}, not {t}", node)
        real_fns = {"SIN", "COS", "TAN", "ASIN", "ACOS", "ATAN", "EXP", "SQRT", "LN", "LOG"}
        if up in real_fns:
            need(1)
            rt = REAL if ts[0] == REAL else LREAL
            return self._arith(f"STD.{up.lower()}({c[0]})", rt), rt
        if up == "ATAN2":
            need(2)
            return f"STD.atan2({c[0]}, {c[1]})", LREAL
        if up == "EXPT":  # Beckhoff: the result is always LREAL
            need(2)
            return self._expt(c[0], c[1]), LREAL
        if up == "ABS":
            need(1)
            return self._arith(f"abs({c[0]})", ts[0]), ts[0]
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
            if t.signed and t != ANY_INT:
                # Infosys documents SHL/SHR/ROL/ROR for bit strings only (BYTE..LWORD: "filled
                # with zeros"); of a signed operand the target's result is not documented. The
                # twin shifts the bit pattern as for the bit string of its width (SHR fills
                # with zeros) and warns; --strict refuses it.
                self.warn("SA0052", f"unusual shift operation: {up} of the signed {t.name} "
                          f"operand (TwinCAT documents {up} for BYTE, WORD, DWORD and LWORD; "
                          f"convert it, e.g. {t.name}_TO_{_UNSIGNED[t.name]}, first)", node)
            if not (checks.is_number(ts[1]) and ts[1].is_integer):
                raise self.error(f"{up} needs an integer shift count, not {ts[1]}", node)
            code = f"STD.{up.lower()}({c[0]}, {c[1]}, {bits})"
            if t.signed and t != ANY_INT:  # the bit pattern read back as the signed type
                code = self.coerce(code, ANY_INT, t, explicit=True)
            return code, t
        if up == "MOVE":
            need(1)
            return c[0], ts[0]
        raise self.error(f"unknown function '{up}'", node)
