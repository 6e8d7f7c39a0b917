"""Run-time helpers that compiled ST calls: arithmetic with PLC exceptions, shifts, the
standard functions and the standard function blocks (TON, TOF, TP, R_TRIG, F_TRIG, CTU, CTD).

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


# ---------------------------------------------------------------- standard function blocks
class _Timer:
    """IN, PT -> Q, ET: the state the three IEC timers share."""
    __slots__ = ("v_in", "v_pt", "v_q", "v_et", "_start", "_prev")
    INPUTS = ("in", "pt")
    OUTPUTS = ("q", "et")
    TYPES = {"in": "BOOL", "pt": "TIME", "q": "BOOL", "et": "TIME"}

    def __init__(self):
        self.v_in = False
        self.v_pt = 0
        self.v_q = False
        self.v_et = 0
        self._start = 0
        self._prev = False


class FB_TON(_Timer):
    """On-delay: Q rises when IN has been TRUE for PT; ET counts up to PT."""
    __slots__ = ()

    def run(self):
        now = CLOCK.now_ms
        if self.v_in:
            if not self._prev:
                self._start = now
            et = now - self._start
            if et >= self.v_pt:
                self.v_q, self.v_et = True, self.v_pt
            else:
                self.v_q, self.v_et = False, et
        else:
            self.v_q, self.v_et = False, 0
        self._prev = self.v_in


class FB_TOF(_Timer):
    """Off-delay: Q follows IN up and falls PT after IN fell."""
    __slots__ = ()

    def run(self):
        now = CLOCK.now_ms
        if self.v_in:
            self.v_q, self.v_et = True, 0
        else:
            if self._prev:
                self._start = now
            if self.v_q:
                et = now - self._start
                if et >= self.v_pt:
                    self.v_q, self.v_et = False, self.v_pt
                else:
                    self.v_et = et
        self._prev = self.v_in


class FB_TP(_Timer):
    """Pulse: Q TRUE for PT from a rising edge of IN."""
    __slots__ = ()

    def run(self):
        now = CLOCK.now_ms
        if self.v_in and not self._prev and not self.v_q:
            self.v_q, self._start = True, now
        if self.v_q:
            et = now - self._start
            if et >= self.v_pt:
                self.v_q, self.v_et = False, self.v_pt
            else:
                self.v_et = et
        elif not self.v_in:
            self.v_et = 0
        self._prev = self.v_in


class _Edge:
    """CLK -> Q: the state both edge detectors share."""
    __slots__ = ("v_clk", "v_q", "_m")
    INPUTS = ("clk",)
    OUTPUTS = ("q",)
    TYPES = {"clk": "BOOL", "q": "BOOL"}

    def __init__(self):
        self.v_clk = False
        self.v_q = False
        self._m = False


class FB_R_TRIG(_Edge):
    __slots__ = ()

    def run(self):
        self.v_q = self.v_clk and not self._m
        self._m = self.v_clk


class FB_F_TRIG(_Edge):
    __slots__ = ()

    def run(self):
        self.v_q = (not self.v_clk) and self._m
        self._m = self.v_clk


class FB_CTU:
    __slots__ = ("v_cu", "v_reset", "v_pv", "v_q", "v_cv", "_m")
    INPUTS = ("cu", "reset", "pv")
    OUTPUTS = ("q", "cv")
    TYPES = {"cu": "BOOL", "reset": "BOOL", "pv": "WORD", "q": "BOOL", "cv": "WORD"}

    def __init__(self):
        self.v_cu = self.v_reset = self.v_q = self._m = False
        self.v_pv = self.v_cv = 0

    def run(self):
        if self.v_reset:
            self.v_cv = 0
        elif self.v_cu and not self._m and self.v_cv < 0xFFFF:
            self.v_cv += 1
        self._m = self.v_cu
        self.v_q = self.v_cv >= self.v_pv


class FB_CTD:
    __slots__ = ("v_cd", "v_load", "v_pv", "v_q", "v_cv", "_m")
    INPUTS = ("cd", "load", "pv")
    OUTPUTS = ("q", "cv")
    TYPES = {"cd": "BOOL", "load": "BOOL", "pv": "WORD", "q": "BOOL", "cv": "WORD"}

    def __init__(self):
        self.v_cd = self.v_load = self.v_q = self._m = False
        self.v_pv = self.v_cv = 0

    def run(self):
        if self.v_load:
            self.v_cv = self.v_pv
        elif self.v_cd and not self._m and self.v_cv > 0:
            self.v_cv -= 1
        self._m = self.v_cd
        self.v_q = self.v_cv <= 0


STANDARD_FBS = {"TON": FB_TON, "TOF": FB_TOF, "TP": FB_TP, "R_TRIG": FB_R_TRIG,
                "F_TRIG": FB_F_TRIG, "CTU": FB_CTU, "CTD": FB_CTD}


def clone(value):
    """A copy of a whole STRUCT, array or block instance (TwinCAT assigns them by memory
    copy)."""
    import copy
    return copy.deepcopy(value)
