"""The compiled PLC (plc/flat.py) behind the interpreter's interface: ``CompiledPLC`` is a
``PLC`` whose state lives in the flat arrays and whose scan is the numba kernel.

Symbols keep their names and checks (the interpreter's ``symbol`` resolves and validates the
name); they become index views into ``F``/``I``: ``get`` reads the slot as the interpreter's
Python value (bool, int, float), ``set`` coerces as the interpreter does and stores it. A PLC
exception in the kernel stops the PLC exactly as the interpreter's ``_stop`` does, with the
same message and the same ST file:line (the kernel reports the site, the origin table maps it).

The interpreter stays the reference: watch, trace and the debugger-like paths use ``PLC``.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import stdlib
from .errors import PLCCompileError, PLCRuntimeError
from .flat import build
from .flat_std import FAULT_INDEX, KernelFault, fault_message
from .runtime import PLC, Symbol
from .types import Elementary

ENGINES = ("interpreted", "compiled")


def _cast(typ):
    if isinstance(typ, Elementary):
        if typ.kind == "bool":
            return bool
        if typ.is_real:
            return float
        return int
    return None


@dataclass
class FlatSymbol(Symbol):
    array: object = None
    slot: int = 0
    cast: object = None

    def get(self):
        return self.cast(self.array.item(self.slot))

    def _store(self, value) -> None:
        try:
            self.array[self.slot] = value
        except OverflowError:  # a 64-bit unsigned value: int64 holds it not
            raise PLCCompileError(f"'{self.display}': {value} does not fit the compiled PLC's "
                                  "int64 slot (run it on the interpreter: rthmt.plc_engine = "
                                  "\"interpreted\")") from None


class CompiledPLC(PLC):
    """A PLC on the compiled path, made from a fresh interpreter ``PLC`` (whose parsing,
    I/O map, checks and symbol names it reuses; its objects are not used after)."""

    engine = "compiled"

    def __init__(self, plc: PLC, fp_exceptions: bool = True):  # noqa: D107 - not PLC's
        self.__dict__.update(plc.__dict__)
        self.inputs, self.outputs = dict(plc.inputs), dict(plc.outputs)  # its own images
        self.kernel = build(plc.project, self.task_names, fp_exceptions, self._input_slots)
        self.F, self.I = self.kernel.layout.F, self.kernel.layout.I
        self._scan = self.kernel.scan_io
        n = len(self._in_fast)
        self._raw = np.zeros(max(n, 1))
        self._present = np.zeros(max(n, 1), dtype=np.bool_)
        try:  # compile (or load from numba's cache) now, not in the first cycle: on copies
            self._scan(self.F.copy(), self.I.copy(), self._raw, self._present, 0)
        except KernelFault:
            pass
        self._out = [(self._flat(sym), sig) for sym, sig in self._out]
        self._copy_in, self._copy_out = self._image_copiers()
        self._in = [(self._flat(sym), sig) for sym, sig in self._in]

    def _input_slots(self, layout) -> list:
        out = []
        for owner, attr, _sig, conv in self._in_fast:
            kind, slot = layout.slots[(id(owner), attr)]
            out.append((kind, slot, conv))
        return out

    def _flat(self, sym: Symbol) -> FlatSymbol:
        if sym.path is not None:
            kind, key = sym.path[-1]
            parent = sym._parent()
        elif sym.index is not None:
            parent, key = getattr(sym.owner, sym.attr), sym.index
        else:
            parent, key = sym.owner, sym.attr
        where = self.kernel.layout.slots.get((id(parent), key))
        cast = _cast(sym.type) if sym.type is not None else None
        if where is None or (sym.type is not None and cast is None):
            raise PLCCompileError(f"'{sym.display}' is not a number or BOOL the compiled PLC "
                                  "holds (a whole array, block instance or STRING): read it "
                                  "on the interpreted path")
        array = self.F if where[0] == "F" else self.I
        if cast is None:
            cast = float if where[0] == "F" else int
        return FlatSymbol(sym.owner, sym.attr, sym.type, sym.display, sym.index, sym.location,
                          sym.path, array=array, slot=where[1], cast=cast)

    def _image_copiers(self):
        """The %Q* image's copy as a generated function, as the interpreter's
        (runtime._image_copiers): each mapped output read from its slot as a Python value.
        The %I* copy is ``_bind_inputs``'s."""
        env = {"F": self.F, "I": self.I, "bool": bool, "int": int, "float": float}
        rows = ["def copy_out(out):"]
        for sym, sig in self._out:
            where = f"{'F' if sym.array is self.F else 'I'}.item({sym.slot})"  # a Python value
            native = (float if sym.array is self.F else int) is sym.cast
            rows.append(f"    out[{sig!r}] = " + (where if native else
                                                  f"{sym.cast.__name__}({where})"))
        rows.append("    return None")
        exec(compile("\n".join(rows), "<compiled plc process image>", "exec"), env)  # noqa: S102
        self._seen_inputs = -1
        return self._bind_inputs, env["copy_out"]

    def _bind_inputs(self, values) -> None:
        """The %I* copy for the inputs ``values`` holds now: the interpreter copies a mapped
        input only when present, so the kernel's ``present`` flags are set here, and the
        copy is generated for the present ones (a raw value into the buffer each; the kernel
        converts). ``inputs`` only grows (write_inputs updates it), so it is bound again
        only when its size changes (or a signal went missing: KeyError)."""
        env = {"raw": self._raw}
        rows = ["def copy_in(values):"]
        for k, (_owner, _attr, sig, _conv) in enumerate(self._in_fast):
            self._present[k] = sig in values
            if self._present[k]:
                rows.append(f"    raw[{k}] = values[{sig!r}]")
        rows.append("    return None")
        exec(compile("\n".join(rows), "<compiled plc inputs>", "exec"), env)  # noqa: S102
        self._copy_in, self._seen_inputs = env["copy_in"], len(values)
        self._copy_in(values)

    def symbol(self, name: str) -> FlatSymbol:
        return self._flat(PLC.symbol(self, name))

    def _located_outputs(self):
        for sym in PLC._located_outputs(self):
            yield self._flat(sym)

    def scan(self) -> dict:
        if self.stopped:
            return self.outputs
        values = self.inputs
        if len(values) != self._seen_inputs:
            self._bind_inputs(values)
        else:
            try:
                self._copy_in(values)
            except KeyError:
                self._bind_inputs(values)
        self._clock_ms += self.cycle_ms
        now = int(round(self._clock_ms))
        stdlib.CLOCK.now_ms = now
        try:
            self._scan(self.F, self.I, self._raw, self._present, now)
        except KernelFault as exc:
            self._halt(self._fault(exc))
            return self.outputs
        out = self.outputs
        self._copy_out(out)
        self.cycles += 1
        return out

    def _fault(self, exc: KernelFault) -> PLCRuntimeError:
        code, site, a, b = exc.args
        lineno, info = self.kernel.sites[site]
        if code == FAULT_INDEX:
            lo, hi = info
            message = f"array bound violation: index {int(a)} outside [{lo}..{hi}]"
        else:
            message = fault_message(code, a, b)
        file, line = None, None
        origin = self.project.origin
        if lineno is not None and 0 < lineno <= len(origin) and origin[lineno - 1][0]:
            file, line = origin[lineno - 1]
        return PLCRuntimeError(message).locate(file, line)


def make_plc(plc: PLC, engine: str, fp_exceptions: bool = True) -> PLC:
    """``plc`` itself (the interpreter) or its compiled twin, by the engine's name."""
    if engine == "interpreted":
        return plc
    if engine == "compiled":
        return CompiledPLC(plc, fp_exceptions)
    raise PLCCompileError(f"unknown PLC engine '{engine}' (one of {', '.join(ENGINES)})")
