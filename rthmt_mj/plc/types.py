"""IEC 61131-3 elementary types as TwinCAT implements them: widths, wrap-around, conversions."""
from __future__ import annotations

import math
import struct
from dataclasses import dataclass, field

from .errors import PLCRuntimeError


@dataclass(frozen=True)
class Elementary:
    name: str
    kind: str  # 'bool', 'int', 'bits', 'real', 'time', 'string'
    bits: int = 0
    signed: bool = False
    # a STRING's size in characters (Infosys "STRING": 80 unless declared STRING(n)); not
    # part of the type's identity: STRING(20) and STRING(80) convert into each other
    length: int = field(default=0, compare=False)

    def __str__(self) -> str:
        if self.kind == "string" and self.length != STRING_DEFAULT_LENGTH:
            return f"STRING({self.length})"
        return {"ANY_INT": "an integer literal", "ANY_REAL": "a REAL literal"}.get(self.name,
                                                                                self.name)

    @property
    def is_integer(self) -> bool:
        return self.kind in ("int", "bits", "time")

    @property
    def is_real(self) -> bool:
        return self.kind == "real"


ELEMENTARY = {t.name: t for t in [
    Elementary("BOOL", "bool", 1),
    Elementary("BYTE", "bits", 8), Elementary("WORD", "bits", 16),
    Elementary("DWORD", "bits", 32), Elementary("LWORD", "bits", 64),
    Elementary("SINT", "int", 8, True), Elementary("INT", "int", 16, True),
    Elementary("DINT", "int", 32, True), Elementary("LINT", "int", 64, True),
    Elementary("USINT", "int", 8), Elementary("UINT", "int", 16),
    Elementary("UDINT", "int", 32), Elementary("ULINT", "int", 64),
    Elementary("REAL", "real", 32), Elementary("LREAL", "real", 64),
    # TIME counts milliseconds in a 32-bit unsigned value, as in TwinCAT
    Elementary("TIME", "time", 32),
    Elementary("STRING", "string", length=80),
]}


def string_type(length: int) -> Elementary:
    """STRING(length): a variable holds at most ``length`` characters (an assignment of a
    longer one keeps its first ``length``, as TwinCAT copies at most the declared size)."""
    return Elementary("STRING", "string", length=length)
# Infosys tc3_plc_intro "STRING" (2529410443): "If no size is specified, 80 bytes are
# reserved"; "the string functions only process lengths between 1 and 255" (Tc2_Standard's
# STRING(255) inputs and results; CONCAT's result "silently truncated", CODESYS Standard)
STRING_DEFAULT_LENGTH = 80
STRING_FUNCTION_LENGTH = 255
# untyped literals adapt to where they go
ANY_INT = Elementary("ANY_INT", "int", 64, True)
ANY_REAL = Elementary("ANY_REAL", "real", 64)

_F32 = struct.Struct("<f")


def to_real32(x: float) -> float:
    """Round to the nearest IEEE 754 single, as a REAL variable stores it."""
    try:
        return _F32.unpack(_F32.pack(x))[0]
    except OverflowError:
        return math.copysign(math.inf, x)


def wrap_signed(x: int, bits: int) -> int:
    half = 1 << (bits - 1)
    return ((x + half) & ((1 << bits) - 1)) - half


def wrap_unsigned(x: int, bits: int) -> int:
    return x & ((1 << bits) - 1)


def round_half_away(x: float) -> int:
    """TwinCAT's REAL to integer conversion: to nearest, halves away from zero."""
    if not math.isfinite(x):
        raise PLCRuntimeError("conversion of a non-finite REAL to an integer")
    a = abs(x)
    whole = math.floor(a)
    n = int(whole) + (1 if a - whole >= 0.5 else 0)  # a - floor(a) is exact for doubles
    return n if x >= 0 else -n


def coerce(value, t: Elementary):
    """Convert a Python value to what a variable of type ``t`` holds (wrap / round)."""
    if t.kind == "bool":
        return bool(value)
    if t.kind == "real":
        return to_real32(float(value)) if t.bits == 32 else float(value)
    if t.kind == "string":
        return str(value)[:t.length or None]
    if isinstance(value, float):
        value = round_half_away(value)
    value = int(value)
    return wrap_signed(value, t.bits) if t.signed else wrap_unsigned(value, t.bits)


def default_value(t: Elementary):
    return {"bool": False, "real": 0.0, "string": ""}.get(t.kind, 0)
