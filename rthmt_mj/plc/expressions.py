"""Expressions: literals, operators, calls of functions and standard functions, and the
implicit conversions between elementary types (a mixin of Scope)."""
from __future__ import annotations

import math
import re

import blark.transform as T

from . import checks, oop
from .calls import Calls
from .model import BOOL, LREAL, REAL, TIME, ArrayT, FBT, PtrT, RefT, _int_literal
from .types import (ANY_INT, ANY_REAL, ELEMENTARY, Elementary, string_type, to_real32,
                    wrap_signed, wrap_unsigned)

# deepest nesting of an expression: Python's parser refuses more than 200 nested parentheses
# and the generated code adds its own; TwinCAT has no such limit, so this is the twin's own
# bound, with a clear error (split the expression with a temporary variable).
MAX_EXPRESSION_DEPTH = 120
# generated expressions already wrapped to their integer type (code -> type), so that storing
# one in a variable of that type does not wrap it twice
_WRAPPED: dict[str, object] = {}
_PLAIN_LITERAL = re.compile(r"-?\d+")
_REAL_LITERAL = re.compile(r"-?[0-9.]+(e[-+]?[0-9]+)?")


_ESCAPES = {"$": "$", "'": "'", '"': '"', "L": "\n", "N": "\n", "P": "\f", "R": "\r",
            "T": "\t"}


def string_literal(text: str, error) -> str:
    """An ST string literal's value: the quotes off, IEC 61131-3's $ escapes resolved ($$, $',
    $L, $N, $P, $R, $T and $hh, two hex digits)."""
    body, out, k = text[1:-1], [], 0
    while k < len(body):
        ch = body[k]
        if ch != "$":
            out.append(ch)
            k += 1
            continue
        nxt = body[k + 1:k + 2]
        if nxt.upper() in _ESCAPES:
            out.append(_ESCAPES[nxt.upper()])
            k += 2
        elif re.fullmatch(r"[0-9A-Fa-f]{2}", body[k + 1:k + 3]):
            out.append(chr(int(body[k + 1:k + 3], 16)))
            k += 3
        else:
            raise error(f"'${nxt}' is not a string escape ($$, $', $L, $N, $P, $R, $T, $hh)")
    return "".join(out)


class Expressions(Calls):
    # -------------------------------------------------------------- expressions
    def expr(self, node):
        """(python code, type) of an expression."""
        self.depth = getattr(self, "depth", 0) + 1
        try:
            if self.depth > MAX_EXPRESSION_DEPTH:
                raise self.error(f"expression nested more than {MAX_EXPRESSION_DEPTH} deep (the "
                                 "twin's bound): split it with a temporary variable", node)
            return self._expr(node)
        finally:
            self.depth -= 1

    def _expr(self, node):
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
            why = checks.literal_error(value, typ if tname else ELEMENTARY["LREAL"],
                                       str(node.value))
            if why:
                raise self.error(why, node)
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
            value = string_literal(str(node.value), lambda m: self.error(m, node))
            return repr(value), string_type(len(value))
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
            if res[0] in ("program", "gvl", "enum", "this", "super"):
                raise self.error(f"'{res[1]}' is not a value", node)
            return res
        if isinstance(node, T.DirectVariable):
            raise self.error("direct addresses (%IX0.0) are not supported; use AT %I* with an "
                             "I/O mapping", node)
        if node is None:
            raise self.error("an expression is missing here", None)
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
            why = checks.literal_error(value, typ)
            if why:
                raise self.error(why, node)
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
            if not checks.is_number(typ) and not (isinstance(typ, Elementary) and typ.kind == "time"):
                raise self.error(f"'-' needs a number, not {typ}", node)
            if _PLAIN_LITERAL.fullmatch(code) or _REAL_LITERAL.fullmatch(code):
                return (code[1:] if code.startswith("-") else "-" + code), typ
            return self._arith(f"(-{code})", typ), typ
        if op == "+":
            return code, typ
        raise self.error(f"operator {op} is not supported", node)

    @staticmethod
    def _expt(base: str, exponent: str) -> str:
        """EXPT of two literals is folded at compile time (EXPT(10, -7) is a constant)."""
        lit = lambda c: _PLAIN_LITERAL.fullmatch(c) or _REAL_LITERAL.fullmatch(c)  # noqa: E731
        if lit(base) and lit(exponent):
            from .stdlib import expt
            value = expt(float(base), float(exponent))
            if math.isfinite(value):
                return repr(value)
        return f"STD.expt({base}, {exponent})"

    @staticmethod
    def _comparable(a, b) -> bool:
        if not (isinstance(a, Elementary) and isinstance(b, Elementary)):
            return False
        group = lambda t: "num" if t.is_integer or t.is_real else t.kind  # noqa: E731
        return group(a) == group(b)

    @staticmethod
    def _arith(code: str, typ) -> str:
        out = Expressions._arith_code(code, typ)
        if out is not code and isinstance(typ, Elementary) and typ.is_integer:
            _WRAPPED[out] = typ
        return out

    @staticmethod
    def _arith_code(code: str, typ) -> str:
        """TwinCAT's register arithmetic: a REAL result is rounded to single precision after
        every operation; a 32- or 64-bit integer result wraps at its width (narrower integers
        are computed in 32-bit registers and wrap when stored)."""
        if not isinstance(typ, Elementary) or typ.name.startswith("ANY"):
            return code
        if typ.is_real and typ.bits == 32:
            return f"STD.REAL32{code}" if code.startswith("(") else f"STD.REAL32({code})"
        if typ.is_integer and typ.kind != "time" and typ.bits >= 32:
            mask = (1 << typ.bits) - 1
            if typ.signed:
                half = 1 << (typ.bits - 1)
                return f"((({code}) + {half} & {mask}) - {half})"
            return f"(({code}) & {mask})"
        return code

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
        timeish = lambda t: isinstance(t, Elementary) and t.kind == "time"  # noqa: E731
        if op in ("+", "-", "*"):
            if not ((num(lt) or timeish(lt)) and (num(rt) or timeish(rt))):
                raise self.error(f"'{op}' needs numbers, not {lt} and {rt}", node)
            typ = self._promote(lt, rt)
            return self._arith(f"({lc} {op} {rc})", typ), typ
        if op == "/":
            if not ((num(lt) or timeish(lt)) and num(rt)):
                raise self.error(f"'/' needs numbers, not {lt} and {rt}", node)
            typ = self._promote(lt, rt)
            fn = "STD.fdiv" if typ.is_real else "STD.idiv"
            return self._arith(f"{fn}({lc}, {rc})", typ), typ
        if op == "MOD":
            typ = self._promote(lt, rt)
            if not (num(lt) and num(rt)) or typ.is_real:
                raise self.error(f"MOD needs integers, not {lt} and {rt}", node)
            return f"STD.imod({lc}, {rc})", typ
        if op == "**":
            if not (num(lt) and num(rt)):
                raise self.error(f"'**' needs numbers, not {lt} and {rt}", node)
            return self._expt(lc, rc), LREAL
        if op in ("=", "<>", "<", ">", "<=", ">="):
            if not self._comparable(lt, rt):
                raise self.error(f"cannot compare {lt} with {rt}", node)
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

    # -------------------------------------------------------------- coercion
    def coerce(self, code: str, src, dst, explicit: bool = False, node=None) -> str:
        node = node if node is not None else getattr(self, "cur_node", None)
        if isinstance(dst, (ArrayT, FBT, PtrT, RefT)) or dst is None:
            if isinstance(dst, FBT) and isinstance(src, FBT) and src != dst and \
                    oop.is_interface(self.c, dst) and oop.implements(self.c, src.name, dst.name):
                return code  # an interface variable holds (a reference to) the instance
            if src != dst:
                raise self.error(f"cannot assign {src} to {dst}", node)
            return code
        if not isinstance(src, Elementary):
            raise self.error(f"cannot convert {src} to {dst}", node)
        if not explicit:
            why = checks.conversion_error(src, dst)
            if why:
                raise self.error(why, node)
            if src == ANY_INT and _PLAIN_LITERAL.fullmatch(code):
                why = checks.literal_error(int(code), dst)
                if why:
                    raise self.error(why, node)
            if src == ANY_REAL and dst.is_real and _REAL_LITERAL.fullmatch(code):
                why = checks.literal_error(float(code), dst)
                if why:
                    raise self.error(why, node)
            note = checks.conversion_warning(src, dst)
            if note:
                self.warn(*note, node)
        if dst.kind == "bool":
            return code if src == BOOL else f"({code} != 0)"
        if dst.kind == "string":
            if src.kind != "string":  # BOOL_TO_STRING, INT_TO_STRING, REAL_TO_STRING, ...
                return f"STD.to_string({code}, {src.name!r})[:{dst.length}]"
            if src.length and src.length <= dst.length:
                return code
            return f"({code})[:{dst.length}]"  # TwinCAT copies at most the declared size
        if dst.is_real:
            if src == dst or (src == ANY_REAL and dst == LREAL) or (src == REAL and dst == LREAL):
                return code  # a REAL is a Python float already
            if _PLAIN_LITERAL.fullmatch(code):
                return repr(to_real32(float(code)) if dst.bits == 32 else float(code))
            if src == REAL and dst.bits == 32 or (src == ANY_REAL and dst == REAL
                                                  and code.startswith("STD.REAL32(")):
                return code
            if dst.bits == 32:
                if _REAL_LITERAL.fullmatch(code):
                    return repr(to_real32(float(code)))
                return f"STD.REAL32({code})"
            return f"float({code})"
        # integer destination
        if src.is_real:
            code = f"STD.ROUND({code})"
        elif src == BOOL:
            code = f"int({code})"
        elif src == dst and re.fullmatch(r"[\w.\[\]]+", code) and not code.isdigit():
            return code  # a plain copy of a variable of the same type
        elif src == dst and _WRAPPED.get(code) == dst:
            return code  # already wrapped to this type by its operation
        if _PLAIN_LITERAL.fullmatch(code):
            value = int(code)
            return str(wrap_signed(value, dst.bits) if dst.signed else wrap_unsigned(value, dst.bits))
        mask = (1 << dst.bits) - 1
        if dst.signed:
            half = 1 << (dst.bits - 1)
            return f"(((({code}) + {half}) & {mask}) - {half})"
        return f"(({code}) & {mask})"
