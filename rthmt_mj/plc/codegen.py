"""Code generation: one Python class per PROGRAM and FUNCTION_BLOCK, one function per FUNCTION,
a Globals container; each generated line remembers the ST file:line it came from."""
from __future__ import annotations

from . import stdlib
from .errors import PLCCompileError
from .model import POU, ArrayT, FBT, _Lines
from .scope import Scope

class CodeGen:
    """Generates the Python module of a collected project (a declarations.Compiler)."""

    def __init__(self, compiler):
        self.c = compiler
        self.pous = compiler.pous
        self.globals = compiler.globals
        self.global_file = compiler.global_file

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
            scope = Scope(self.c, None, self.global_file[n])
            out.add(2, f"self.v_{n} = {scope.initial(var)}", (self.global_file[n], var.line))
        for pou in self.pous.values():
            if pou.kind == "function":
                self._gen_function(out, pou)
            elif pou.kind == "interface":
                continue  # signatures only: an interface variable holds a block instance
            else:
                self._gen_class(out, pou)
        out.add(0, "G = Globals()")  # after the classes its members may be instances of
        for pou in self.pous.values():
            if pou.kind == "program":
                out.add(0, f"P_{pou.name} = PB_{pou.name}()")
        return "\n".join(out.rows) + "\n", out.origin

    def _check_type(self, typ, file, line):
        if isinstance(typ, ArrayT):
            self._check_type(typ.elem, file, line)
        elif isinstance(typ, FBT):
            if typ.name.upper() not in stdlib.STANDARD_FBS and (
                    typ.name not in self.pous or self.pous[typ.name].kind not in ("function_block", "struct",
                                                                    "interface")):
                raise PLCCompileError(f"unknown type '{typ}'", file, line)

    def _gen_class(self, out: _Lines, pou: POU) -> None:
        scope = Scope(self.c, pou, pou.file)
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
        for method in pou.methods.values():
            self._gen_method(out, pou, method)
        base = self.c.pous.get(pou.extends) if pou.extends else None
        while base is not None:  # SUPER^() and SUPER^.M() of every ancestor
            out.add(1, f"def s_{base.name}(self):")
            bscope = Scope(self.c, base, base.file)
            bscope.fb = pou
            bscope.unit = base.body_unit or base.unit
            start = len(out.rows)
            bscope.statements(out, 2, base.body)
            if len(out.rows) == start:
                out.add(2, "pass")
            for method in base.methods.values():
                self._gen_method(out, pou, method, prefix=f"sm_{base.name}_")
            base = self.c.pous.get(base.extends) if base.extends else None

    def _gen_method(self, out: _Lines, fb: POU, m: POU, prefix: str = "m_") -> None:
        """A METHOD: a Python method of the block's class; its VAR_INPUT are arguments, its
        VAR are fresh every call (as TwinCAT's method stack), the block's variables are
        self's."""
        scope = Scope(self.c, m, m.file, function=True)
        scope.fb = fb
        if any(v.section in ("output", "in_out") for v in m.vars.values()):
            raise PLCCompileError("VAR_OUTPUT and VAR_IN_OUT in a METHOD are not supported",
                                  m.file, m.unit.file_line(m.decl.meta.line))
        inputs = [v for v in m.vars.values() if v.section == "input"]
        args = "".join(f", v_{v.name}={scope.initial(v)}" for v in inputs)
        out.add(1, f"def {prefix}{m.name}(self{args}):",
                (m.file, m.unit.file_line(m.decl.meta.line)))
        out.add(2, f"v_{m.name} = {scope.default_code(m.return_type) if m.return_type else 'None'}")
        for v in m.vars.values():
            if v.section != "input":
                out.add(2, f"v_{v.name} = {scope.initial(v)}", (m.file, v.line))
        scope.unit = m.body_unit or m.unit
        scope.statements(out, 2, m.body)
        out.add(2, f"return v_{m.name}")

    def _gen_function(self, out: _Lines, pou: POU) -> None:
        scope = Scope(self.c, pou, pou.file, function=True)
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

