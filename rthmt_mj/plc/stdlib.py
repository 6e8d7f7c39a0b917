"""Run-time helpers that compiled ST calls: arithmetic with PLC exceptions, shifts, the
standard functions (the standard function blocks are in stdfbs.py).

Standard FBs read the PLC clock (``CLOCK.now_ms``), which the runtime advances by the task's
cycle time at every scan, as TwinCAT's timers follow the task time.
"""
from __future__ import annotations

import math
import time

from .errors import PLCRuntimeError, PlcFault
from .types import round_half_away, to_real32


class Clock:
    __slots__ = ("now_ms",)

    def __init__(self):
        self.now_ms = 0


CLOCK = Clock()


def idiv(a: int, b: int) -> int:
    if b == 0:
        raise PLCRuntimeError("integer division by zero")
    q = abs(a) // abs(b)
    return q if (a >= 0) == (b >= 0) else -q


def imod(a: int, b: int) -> int:
    if b == 0:
        raise PLCRuntimeError("division by zero in MOD")
    return a - b * idiv(a, b)


def fdiv(a: float, b: float) -> float:
    if b == 0:
        raise PLCRuntimeError("floating point division by zero")
    return a / b


def index(i: int, lo: int, hi: int) -> int:
    if not lo <= i <= hi:
        raise PLCRuntimeError(f"array bound violation: index {i} outside [{lo}..{hi}]")
    return i - lo


def shl(x: int, n: int, bits: int) -> int:
    return (x << n) & ((1 << bits) - 1) if n < bits else 0


def shr(x: int, n: int, bits: int) -> int:
    """Logical right shift of the operand's bit pattern (Beckhoff: left bits fill with 0)."""
    return ((x & ((1 << bits) - 1)) >> n) if n < bits else 0


def rol(x: int, n: int, bits: int) -> int:
    x &= (1 << bits) - 1
    n %= bits
    return ((x << n) | (x >> (bits - n))) & ((1 << bits) - 1)


def ror(x: int, n: int, bits: int) -> int:
    x &= (1 << bits) - 1
    n %= bits
    return ((x >> n) | (x << (bits - n))) & ((1 << bits) - 1)


def _ieee(fn, *args) -> float:
    """A libm function as TwinCAT's runtime computes it: NaN or infinity where the result is
    undefined or overflows (ASIN(2.0) = NaN, EXP(1000.0) = +inf, LN(0.0) = -inf), never an
    exception; the ST's own guards (x <> x) then act."""
    try:
        return fn(*args)
    except OverflowError:
        return math.inf
    except (ValueError, ZeroDivisionError):
        return math.nan


def expt(a, b) -> float:
    """EXPT (always LREAL in TwinCAT); IEEE results where libm gives them: 0 ** -1 = +inf,
    an overflow = +-inf, a negative base with a fractional exponent = NaN."""
    try:
        return math.pow(a, b)
    except (OverflowError, ValueError):
        return _expt_special(float(a), float(b))


def _expt_special(a: float, b: float) -> float:
    if a == 0.0 and b < 0:
        return math.inf
    if a < 0 and not b.is_integer():
        return math.nan
    odd = b.is_integer() and int(b) % 2 == 1
    return -math.inf if a < 0 and odd else math.inf


def sqrt(x) -> float:
    return math.sqrt(x) if x >= 0 else math.nan


def ln(x) -> float:
    if x > 0:
        return math.log(x)
    return -math.inf if x == 0 else math.nan


def log(x) -> float:
    if x > 0:
        return math.log10(x)
    return -math.inf if x == 0 else math.nan


log10 = log


def exp(x) -> float:
    return _ieee(math.exp, x)


def sin(x) -> float:
    try:
        return _sin(x)
    except ValueError:  # SIN(inf)
        return math.nan


def cos(x) -> float:
    try:
        return _cos(x)
    except ValueError:
        return math.nan


def tan(x) -> float:
    try:
        return _tan(x)
    except ValueError:
        return math.nan


_sin, _cos, _tan = math.sin, math.cos, math.tan


def asin(x) -> float:
    return _ieee(math.asin, x)


def acos(x) -> float:
    return _ieee(math.acos, x)


def atan(x) -> float:
    return math.atan(x)


def atan2(y, x) -> float:
    return _ieee(math.atan2, y, x)


# ---------------------------------------------------------------- VAR_IN_OUT references
class AttrRef:
    """A reference to a variable held as an attribute (of a POU instance or the globals)."""
    __slots__ = ("o", "a")

    def __init__(self, owner, attr):
        self.o, self.a = owner, attr

    @property
    def v(self):
        return getattr(self.o, self.a)

    @v.setter
    def v(self, value):
        setattr(self.o, self.a, value)


class ItemRef:
    """A reference to an array element."""
    __slots__ = ("o", "i")

    def __init__(self, seq, index):
        self.o, self.i = seq, index

    @property
    def v(self):
        return self.o[self.i]

    @v.setter
    def v(self, value):
        self.o[self.i] = value


class _Unbound:
    """A VAR_IN_OUT before the first call: using it is a PLC exception (TwinCAT: a page
    fault through a null reference)."""
    __slots__ = ()

    @property
    def v(self):
        raise PLCRuntimeError("VAR_IN_OUT used before a call passed it a variable")

    @v.setter
    def v(self, value):
        raise PLCRuntimeError("VAR_IN_OUT used before a call passed it a variable")


UNBOUND = _Unbound()


# ---------------------------------------------------------------- cycle watchdog
class Watchdog:
    """The scan's wall-time budget (TwinCAT's exceed counter): the runtime sets ``deadline``
    before each scan; every loop back-edge of the generated code compares the clock with it.
    Straight-line code always ends, so only loops are checked (cheap: one clock read)."""
    __slots__ = ("deadline", "budget_s")

    def __init__(self):
        self.deadline = math.inf
        self.budget_s = math.inf


WATCHDOG = Watchdog()
perf = time.perf_counter


def overrun():
    raise PlcFault(f"cycle watchdog: the scan ran past its budget of "
                   f"{WATCHDOG.budget_s * 1e3:g} ms (an endless or too long loop)")


def limit(mn, x, mx):
    return mn if x < mn else mx if x > mx else x


def sel(g, a, b):
    return b if g else a


def mux(k, *values):
    if not 0 <= k < len(values):
        raise PLCRuntimeError(f"MUX selector {k} outside 0..{len(values) - 1}")
    return values[k]


def trunc(x) -> int:
    if not math.isfinite(x):
        raise PLCRuntimeError("TRUNC of a non-finite REAL")
    return int(x)


REAL32 = to_real32
ROUND = round_half_away



def clone(value):
    """A copy of a whole STRUCT, array or block instance (TwinCAT assigns them by memory
    copy)."""
    import copy
    return copy.deepcopy(value)


# Tc2_Standard's string functions and the STRING conversions (strings.py)
from .strings import (s_concat, s_delete, s_find, s_insert, s_left, s_len,  # noqa: E402,F401
                      s_mid, s_replace, s_right, string_to, to_string)

# the standard function blocks, as STD.FB_TON etc. for the generated code
from .stdfbs import (FB_CTD, FB_CTU, FB_F_TRIG, FB_R_TRIG, FB_TOF, FB_TON, FB_TP,  # noqa: E402,F401
                     STANDARD_FBS)


# ---------------------------------------------------------------- floating-point exceptions
# TwinCAT's task option "Floating Point Exceptions" (Beckhoff Infosys, TE1400/TE1420
# "Exception handling"): on by default, a divide-by-zero or an invalid operation stops the
# program with an error; off, every such operation yields its IEEE value (+-inf, NaN) and the
# program goes on (the ST's own x <> x guards then act). An overflow (EXP(1000.0)) is +inf
# either way; a NaN operand gives NaN without an exception (a quiet NaN, IEEE 754).
FP_EXCEPTIONS_DEFAULT = True


def _invalid(what: str):
    raise PLCRuntimeError(f"floating-point exception: {what} (the task's Floating Point "
                          "Exceptions are on, as TwinCAT's default; [plc] fp_exceptions = false "
                          "gives NaN/inf instead)")


def _strict_sqrt(x):
    return math.sqrt(x) if x >= 0 or x != x else _invalid(f"SQRT({x:g}), a negative number")


def _strict_log(fn, name):
    def f(x):
        if x > 0 or x != x or x == math.inf:
            return fn(x)
        return _invalid(f"{name}({x:g}): " + ("a division by zero" if x == 0 else
                                             "a negative number"))
    return f


def _strict_arc(fn, name):
    def f(x):
        if -1.0 <= x <= 1.0 or x != x:
            return fn(x)
        return _invalid(f"{name}({x:g}), outside -1..1")
    return f


def _strict_expt(a, b):
    if a == 0 and b < 0:
        return _invalid(f"EXPT({a:g}, {b:g}), a division by zero")
    if a < 0 and b == b and b not in (math.inf, -math.inf) and not float(b).is_integer():
        return _invalid(f"EXPT({a:g}, {b:g}), a negative base to a fractional power")
    return expt(a, b)


def _strict_trig(fn, name):
    def f(x):
        if x in (math.inf, -math.inf):
            return _invalid(f"{name}({x:g})")
        return fn(x)
    return f


def _ieee_fdiv(a: float, b: float) -> float:
    if b == 0:
        if a == 0 or a != a:
            return math.nan
        return math.copysign(math.inf, a) * math.copysign(1.0, b)
    return a / b


def runtime(fp_exceptions: bool = FP_EXCEPTIONS_DEFAULT):
    """The standard library a compiled project calls (its ``STD``), with the task's floating-
    point exceptions on (a divide-by-zero or invalid operation stops the PLC with file:line)
    or off (IEEE values)."""
    import types

    std = types.SimpleNamespace(**{k: v for k, v in globals().items() if not k.startswith("__")})
    if fp_exceptions:
        std.fdiv = fdiv  # raises on a zero divisor
        std.sqrt = _strict_sqrt
        std.ln = _strict_log(math.log, "LN")
        std.log = std.log10 = _strict_log(math.log10, "LOG")
        std.asin = _strict_arc(math.asin, "ASIN")
        std.acos = _strict_arc(math.acos, "ACOS")
        std.expt = _strict_expt
        std.sin = _strict_trig(sin, "SIN")
        std.cos = _strict_trig(cos, "COS")
        std.tan = _strict_trig(tan, "TAN")
    else:
        std.fdiv = _ieee_fdiv
    return std
