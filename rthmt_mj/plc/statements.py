"""Statements: assignments, IF, CASE, FOR, WHILE, REPEAT, EXIT, RETURN and calls of function
block instances and programs (a mixin of Scope)."""
from __future__ import annotations

import blark.transform as T

import re

from . import oop, stdlib
from .model import BOOL, FBT, ArrayT, RefT, _Lines, _lower
from .types import ANY_INT, ELEMENTARY

_PLAIN = re.compile(r"-?\d+")


def icode_shown(node) -> str:
    """An instance reference as written in the source."""
    if isinstance(node, T.SimpleVariable):
        return str(node.name)
    return str(node)


class Statements:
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
        res = self.variable(target, write=True)
        if res[0] in ("program", "gvl", "enum", "this", "super"):
            raise self.error("cannot assign to a program, a global list or a type", target)
        if res[0] == "prop_set":  # inst.Prop := x calls the PROPERTY's SET
            _, obj, setter = res
            arg = next(iter(setter.vars.values()))
            out.add(ind, f"{obj}.m_{setter.name}(v_{arg.name}="
                         f"{self.coerce(code, typ, arg.type)})", origin)
            return
        if res[0] == "bit":
            _, base, btyp, bit = res
            value = self.coerce(code, typ, BOOL)
            mask = (1 << btyp.bits) - 1
            setv = self.coerce(f"({base} | {1 << bit})", ANY_INT, btyp, explicit=True)
            clr = self.coerce(f"({base} & {mask ^ (1 << bit)})", ANY_INT, btyp, explicit=True)
            out.add(ind, f"{base} = {setv} if {value} else {clr}", origin)
            return
        tcode, ttype = res
        if _PLAIN.fullmatch(tcode):
            raise self.error("cannot assign to a constant", target)
        value = self.coerce(code, typ, ttype)
        # a copy of the whole structure, as TwinCAT's memory copy (an interface variable
        # holds a reference to the instance instead)
        if isinstance(ttype, (FBT, ArrayT)) and not oop.is_interface(self.c, ttype):
            value = f"STD.clone({value})"
        out.add(ind, f"{tcode} = {value}", origin)

    def condition(self, node) -> str:
        """An IF/ELSIF/WHILE/UNTIL condition: TwinCAT refuses anything but a BOOL."""
        code, typ = self.expr(node)
        if typ != BOOL:
            raise self.error(f"the condition must be BOOL, not {typ}", node)
        return code

    def watchdog(self, out: _Lines, ind: int, origin) -> None:
        out.add(ind, "if STD.perf() > STD.WATCHDOG.deadline: STD.overrun()", origin)

    def statement(self, out: _Lines, ind: int, st) -> None:
        origin = (self.file, self.line(st))
        self.cur_node = st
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
            out.add(ind, f"if {self.condition(st.if_expression)}:", origin)
            self._body(out, ind + 1, st.statements)
            for clause in st.else_ifs or []:
                out.add(ind, f"elif {self.condition(clause.if_expression)}:",
                        (self.file, self.line(clause)))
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
            if var[0] in ("bit", "program", "gvl", "enum", "this", "super"):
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
            self.watchdog(out, ind + 1, origin)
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
            out.add(ind, f"while {self.condition(st.expression)}:", origin)
            self.watchdog(out, ind + 1, origin)
            self.loop_depth += 1
            self._body(out, ind + 1, st.statements)
            self.loop_depth -= 1
            return
        if isinstance(st, T.RepeatStatement):
            out.add(ind, "while True:", origin)
            self.watchdog(out, ind + 1, origin)
            self.loop_depth += 1
            self._body(out, ind + 1, st.statements)
            self.loop_depth -= 1
            out.add(ind + 1, f"if {self.condition(st.expression)}:", origin)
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
        if isinstance(st, T.ReferenceAssignmentStatement):  # r REF= x
            self.raw_ref = True
            try:
                res = self.variable(st.variable, write=True)
            finally:
                self.raw_ref = False
            if res[0] in ("bit", "program", "gvl", "enum", "this", "super") or \
                    not isinstance(res[1], RefT):
                raise self.error("REF= needs a REFERENCE TO variable on its left", st)
            out.add(ind, f"{res[0]} = {self.reference(st.expression, res[1].elem)}", origin)
            return
        if isinstance(st, T.FunctionCallStatement):
            self._call_statement(out, ind, st, origin)
            return
        if isinstance(st, (T.LabeledStatement, T.JumpStatement)):
            raise self.error("JMP and labels are not supported", st)
        raise self.error(f"{type(st).__name__} is not supported", st)

    def _call_statement(self, out, ind, st, origin):
        name = st.name
        if isinstance(name, T.SimpleVariable) and str(name.name).lower() == "super" and \
                name.dereferenced:
            res = self.lookup("SUPER", st)
            if res[0] != "super" or st.parameters:
                raise self.error("SUPER^() needs a block that EXTENDS another, and no "
                                 "arguments", st)
            out.add(ind, f"self.s_{res[1]}()", origin)
            return
        if self.method_target(name) is not None:  # inst.Method(...); its result is dropped
            code, _ = self._call_expr(T.FunctionCall(name=name, parameters=st.parameters,
                                                     dereferenced=False, meta=st.meta))
            out.add(ind, code, origin)
            return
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
        if inst[0] in ("bit", "program", "gvl", "enum", "this", "super") or not isinstance(inst[1], FBT):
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
        if std is None:
            fb = self.c.pous[itype.name]
            for key, var in fb.vars.items():
                if var.section == "in_out":
                    if key not in named:
                        raise self.error(f"the call of '{icode_shown(name)}' misses the "
                                         f"VAR_IN_OUT argument '{var.display}' of "
                                         f"{fb.display}", st)
                    if not isinstance(named[key], (T.SimpleVariable, T.MultiElementVariable)):
                        raise self.error(f"VAR_IN_OUT '{var.display}' needs a variable, not "
                                         "an expression", named[key])
        for key, value in named.items():
            if key not in inputs:
                raise self.error(f"'{key}' is not an input of this function block", st)
            if std is None and fb.vars[key].section == "in_out":
                out.add(ind, f"{tmp}.v_{key} = {self.reference(value, types[key])}", origin)
                continue
            code, typ = self.expr(value)
            out.add(ind, f"{tmp}.v_{key} = {self.coerce(code, typ, types[key])}", origin)
        out.add(ind, f"{tmp}.run()", origin)
        for p in outs:
            key = _lower(p.name.name)
            if key not in outputs:
                raise self.error(f"'{key}' is not an output of this function block", st)
            value = f"(not {tmp}.v_{key})" if p.inverted else f"{tmp}.v_{key}"
            self.assign(out, ind, p.value, value, types[key], origin)

    def reference(self, node, typ) -> str:
        """A VAR_IN_OUT argument: a reference to the caller's variable (TwinCAT passes its
        address), so every write through it shows at once in the variable itself."""
        res = self.address_of(node)
        if res[0] in ("bit", "program", "gvl", "enum", "this", "super"):
            raise self.error("a VAR_IN_OUT argument must be a whole variable", node)
        code, vtype = res
        if vtype != typ:
            raise self.error(f"VAR_IN_OUT of type {typ} cannot refer to a {vtype}", node)
        if code.endswith("]"):
            depth, k = 0, len(code) - 1
            while k >= 0:
                depth += {"]": 1, "[": -1}.get(code[k], 0)
                if depth == 0:
                    break
                k -= 1
            return f"STD.ItemRef({code[:k]}, {code[k + 1:-1]})"
        owner, attr = code.rsplit(".", 1) if "." in code else (None, code)
        if owner is None:  # a FUNCTION's local: no object to refer to
            raise self.error("a VAR_IN_OUT argument from a FUNCTION's local is not supported",
                             node)
        return f"STD.AttrRef({owner}, {attr!r})"
