"""The standard library of the compiled PLC path (plc/flat.py): stdlib.py's helpers as numba
functions over int64 / float64, with the same results and the same PLC exceptions.

A PLC exception inside the kernel is raised as ``KernelFault(code, site, a, b)``: ``code`` one
of the FAULT_* below, ``site`` the generated interpreter line it came from (its ST file:line
through the project's origin table), ``a``/``b`` the operands the message quotes. The runtime
(plc/flat_runtime.py) turns it into the interpreter's PLCRuntimeError with the same text.

Integers are int64 where the interpreter's are Python ints. Every integer the generated code
stores is wrapped to its variable's width (at most 32 bits here: 64-bit integer types are
refused by flat.py), so int64 arithmetic, which wraps modulo 2**64, gives the same stored
values for + - * << (equal modulo 2**32). A REAL converted to an integer (ROUND) beyond the
int64 range is reduced modulo 2**64 exactly (fmod is exact), as the wrap that follows
would reduce the interpreter's exact integer.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

FAULT_IDIV = 1
FAULT_MOD = 2
FAULT_FDIV = 3
FAULT_INDEX = 4
FAULT_ROUND = 5
FAULT_TRUNC = 6
FAULT_SQRT = 7
FAULT_LN = 8
FAULT_LOG = 9
FAULT_ASIN = 10
FAULT_ACOS = 11
FAULT_EXPT = 12
FAULT_SIN = 13
FAULT_COS = 14
FAULT_TAN = 15
FAULT_MUX = 16


class KernelFault(Exception):
    """A PLC exception raised inside the compiled scan: (code, site, a, b)."""


_TWO64 = 18446744073709551616.0
_TWO63 = 9223372036854775808.0


@njit(cache=True)
def _wide_int(a):
    """An integer-valued double a >= 0 as int64 modulo 2**64 (two's complement)."""
    if a < _TWO63:
        return np.int64(a)
    r = np.fmod(a, _TWO64)
    if r >= _TWO63:
        r -= _TWO64
    return np.int64(r)


@njit(cache=True)
def idiv(a, b, site):
    if b == 0:
        raise KernelFault(FAULT_IDIV, site, 0.0, 0.0)
    q = abs(a) // abs(b)
    return q if (a >= 0) == (b >= 0) else -q


@njit(cache=True)
def imod(a, b, site):
    if b == 0:
        raise KernelFault(FAULT_MOD, site, 0.0, 0.0)
    q = abs(a) // abs(b)
    q = q if (a >= 0) == (b >= 0) else -q
    return a - b * q


@njit(cache=True)
def fdiv(a, b, site):
    if b == 0:
        raise KernelFault(FAULT_FDIV, site, 0.0, 0.0)
    return a / b


@njit(cache=True)
def fdiv_ieee(a, b, site):
    if b == 0:
        if a == 0 or a != a:
            return math.nan
        return math.copysign(math.inf, a) * math.copysign(1.0, b)
    return a / b


@njit(cache=True)
def index(i, lo, hi, site):
    if not lo <= i <= hi:
        raise KernelFault(FAULT_INDEX, site, float(i), 0.0)
    return i - lo


@njit(cache=True)
def shl(x, n, bits):
    if n < bits:
        return (x << n) & ((np.int64(1) << bits) - 1)
    return np.int64(0)


@njit(cache=True)
def shr(x, n, bits):
    if n < bits:
        return (x & ((np.int64(1) << bits) - 1)) >> n
    return np.int64(0)


@njit(cache=True)
def rol(x, n, bits):
    m = (np.int64(1) << bits) - 1
    x = x & m
    n = n % bits
    return ((x << n) | (x >> (bits - n))) & m


@njit(cache=True)
def ror(x, n, bits):
    m = (np.int64(1) << bits) - 1
    x = x & m
    n = n % bits
    return ((x >> n) | (x << (bits - n))) & m


@njit(cache=True)
def ROUND(x, site):
    if not math.isfinite(x):
        raise KernelFault(FAULT_ROUND, site, 0.0, 0.0)
    a = abs(x)
    whole = math.floor(a)
    n = _wide_int(whole) + (1 if a - whole >= 0.5 else 0)
    return n if x >= 0 else -n


@njit(cache=True)
def trunc(x, site):
    if not math.isfinite(x):
        raise KernelFault(FAULT_TRUNC, site, 0.0, 0.0)
    n = _wide_int(math.floor(abs(x)))
    return n if x >= 0 else -n


@njit(cache=True)
def REAL32(x):
    return float(np.float32(x))


@njit(cache=True)
def limit(mn, x, mx):
    return mn if x < mn else mx if x > mx else x


@njit(cache=True)
def sel(g, a, b):
    return b if g else a


# ------------------------------------------------- the functions, IEEE (exceptions off)
@njit(cache=True)
def sqrt_ieee(x, site):
    return math.sqrt(x) if x >= 0 else math.nan


@njit(cache=True)
def ln_ieee(x, site):
    if x > 0:
        return math.log(x)
    return -math.inf if x == 0 else math.nan


@njit(cache=True)
def log_ieee(x, site):
    if x > 0:
        return math.log10(x)
    return -math.inf if x == 0 else math.nan


@njit(cache=True)
def exp(x, site):
    return math.exp(x)


@njit(cache=True)
def trig_ieee(x, site, which):
    if math.isinf(x):
        return math.nan
    if which == 0:
        return math.sin(x)
    if which == 1:
        return math.cos(x)
    return math.tan(x)


@njit(cache=True)
def asin_ieee(x, site):
    return math.asin(x) if -1.0 <= x <= 1.0 or x != x else math.nan


@njit(cache=True)
def acos_ieee(x, site):
    return math.acos(x) if -1.0 <= x <= 1.0 or x != x else math.nan


@njit(cache=True)
def atan(x, site):
    return math.atan(x)


@njit(cache=True)
def atan2(y, x, site):
    return math.atan2(y, x)


@njit(cache=True)
def expt_ieee(a, b, site):
    a = float(a)
    b = float(b)
    if a == 0.0 and b < 0:
        return math.inf
    if a < 0 and math.isfinite(b) and b != math.floor(b):
        return math.nan
    return math.pow(a, b)


# ------------------------------------------------- the functions, strict (exceptions on)
@njit(cache=True)
def sqrt_strict(x, site):
    if x >= 0 or x != x:
        return math.sqrt(x)
    raise KernelFault(FAULT_SQRT, site, float(x), 0.0)


@njit(cache=True)
def ln_strict(x, site):
    if x > 0 or x != x or x == math.inf:
        return math.log(x)
    raise KernelFault(FAULT_LN, site, float(x), 0.0)


@njit(cache=True)
def log_strict(x, site):
    if x > 0 or x != x or x == math.inf:
        return math.log10(x)
    raise KernelFault(FAULT_LOG, site, float(x), 0.0)


@njit(cache=True)
def asin_strict(x, site):
    if -1.0 <= x <= 1.0 or x != x:
        return math.asin(x)
    raise KernelFault(FAULT_ASIN, site, float(x), 0.0)


@njit(cache=True)
def acos_strict(x, site):
    if -1.0 <= x <= 1.0 or x != x:
        return math.acos(x)
    raise KernelFault(FAULT_ACOS, site, float(x), 0.0)


@njit(cache=True)
def expt_strict(a, b, site):
    fa = float(a)
    fb = float(b)
    if fa == 0 and fb < 0:
        raise KernelFault(FAULT_EXPT, site, fa, fb)
    if fa < 0 and fb == fb and not math.isinf(fb) and fb != math.floor(fb):
        raise KernelFault(FAULT_EXPT, site, fa, fb)
    return expt_ieee(a, b, site)


@njit(cache=True)
def trig_strict(x, site, which):
    if math.isinf(x):
        raise KernelFault(FAULT_SIN + which, site, float(x), 0.0)
    if which == 0:
        return math.sin(x)
    if which == 1:
        return math.cos(x)
    return math.tan(x)


def fault_message(code: int, a: float, b: float) -> str:
    """The interpreter's message (stdlib.py) for a kernel fault."""
    fp = ("floating-point exception: {} (the task's Floating Point Exceptions are on, as "
          "TwinCAT's default; [plc] fp_exceptions = false gives NaN/inf instead)")
    return {
        FAULT_IDIV: lambda: "integer division by zero",
        FAULT_MOD: lambda: "division by zero in MOD",
        FAULT_FDIV: lambda: "floating point division by zero",
        FAULT_INDEX: lambda: None,  # built by the runtime, which knows the bounds
        FAULT_ROUND: lambda: "conversion of a non-finite REAL to an integer",
        FAULT_TRUNC: lambda: "TRUNC of a non-finite REAL",
        FAULT_SQRT: lambda: fp.format(f"SQRT({a:g}), a negative number"),
        FAULT_LN: lambda: fp.format(f"LN({a:g}): " + ("a division by zero" if a == 0
                                                        else "a negative number")),
        FAULT_LOG: lambda: fp.format(f"LOG({a:g}): " + ("a division by zero" if a == 0
                                                          else "a negative number")),
        FAULT_ASIN: lambda: fp.format(f"ASIN({a:g}), outside -1..1"),
        FAULT_ACOS: lambda: fp.format(f"ACOS({a:g}), outside -1..1"),
        FAULT_EXPT: lambda: fp.format(f"EXPT({a:g}, {b:g}), " + (
            "a division by zero" if a == 0 else "a negative base to a fractional power")),
        FAULT_SIN: lambda: fp.format(f"SIN({a:g})"),
        FAULT_COS: lambda: fp.format(f"COS({a:g})"),
        FAULT_TAN: lambda: fp.format(f"TAN({a:g})"),
    }[code]()
