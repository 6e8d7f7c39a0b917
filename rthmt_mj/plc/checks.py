"""TwinCAT 3's compile errors that the twin reproduces, so that ST which runs here also builds
there: implicit conversions TwinCAT refuses, literals outside their type's range, conditions
that are not BOOL, writes to constants and to other POUs' locals, access to a function block's
internals, unqualified names of a ``{attribute 'qualified_only'}`` global list.

Implicit conversions (TwinCAT: an error, not a warning):
    BOOL <- anything but BOOL;  anything but BOOL <- BOOL;  STRING <-> numbers or TIME;
    TIME <- REAL/LREAL.
Accepted as TwinCAT accepts them (it warns where information may be lost): integer <-> integer
of any width, integer -> REAL/LREAL, REAL <-> LREAL, REAL/LREAL -> integer (rounded),
TIME <-> integer.
"""
from __future__ import annotations

import math

from .types import Elementary

# What other POUs may do with a POU's variables, by section (TwinCAT 3):
#   a PROGRAM's: read any; write only VAR_INPUT.
#   a FUNCTION_BLOCK instance's: read VAR_INPUT and VAR_OUTPUT, write only VAR_INPUT;
#   VAR, VAR_TEMP, VAR_STAT, VAR_IN_OUT are internal.
PROGRAM_WRITABLE = ("input",)
FB_READABLE = ("input", "output")
FB_WRITABLE = ("input",)

REAL32_MAX = 3.4028234663852886e38
SECTION_NAMES = {"var": "VAR", "input": "VAR_INPUT", "output": "VAR_OUTPUT",
                 "in_out": "VAR_IN_OUT", "temp": "VAR_TEMP", "stat": "VAR_STAT",
                 "global": "VAR_GLOBAL"}


def conversion_error(src, dst) -> str | None:
    """Why TwinCAT refuses an implicit conversion of ``src`` to ``dst`` (None: accepted)."""
    if not (isinstance(src, Elementary) and isinstance(dst, Elementary)):
        return None if src == dst else f"cannot convert {src} to {dst}"
    if src == dst:
        return None
    if (dst.kind == "bool") != (src.kind == "bool"):
        return f"cannot convert {src} to {dst}"
    if (dst.kind == "string") != (src.kind == "string"):
        return f"cannot convert {src} to {dst}"
    if dst.kind == "time" and src.is_real:
        return f"cannot convert {src} to {dst}"
    return None


def conversion_warning(src, dst) -> tuple[str, str] | None:
    """TwinCAT's static-analysis warning for an implicit conversion it accepts (None: none):
    SA0131 narrowing (LREAL to REAL, REAL/LREAL to an integer, an integer to a narrower one),
    SA0132 signed <-> unsigned (of integers and bit strings of any width). Untyped literals
    are not conversions (their range is checked as an error)."""
    if not (isinstance(src, Elementary) and isinstance(dst, Elementary)) or src == dst or \
            src.name in ("ANY_INT", "ANY_REAL") or "bool" in (src.kind, dst.kind) or \
            "string" in (src.kind, dst.kind) or "time" in (src.kind, dst.kind):
        return None
    if src.is_real and (dst.is_integer or dst.bits < src.bits):
        return "SA0131", f"implicit narrowing conversion from {src} to {dst}"
    if src.is_integer and dst.is_integer:
        if dst.bits < src.bits:
            return "SA0131", f"implicit narrowing conversion from {src} to {dst}"
        if src.signed != dst.signed:
            return "SA0132", f"implicit signed/unsigned conversion from {src} to {dst}"
    return None


def integer_range(t: Elementary) -> tuple[int, int]:
    if t.signed:
        return -(1 << (t.bits - 1)), (1 << (t.bits - 1)) - 1
    return 0, (1 << t.bits) - 1


def literal_error(value, dst: Elementary, text: str | None = None) -> str | None:
    """A literal that does not fit its destination's type (TwinCAT: 'out of range')."""
    if isinstance(value, bool) or not isinstance(dst, Elementary):
        return None
    if dst.is_integer and isinstance(value, int):
        lo, hi = integer_range(dst)
        if not lo <= value <= hi:
            return f"the literal {value} is outside the range of {dst} ({lo}..{hi})"
    if dst.is_real and isinstance(value, (int, float)):
        limit = REAL32_MAX if dst.bits == 32 else 1.7976931348623157e308
        if not math.isfinite(float(value)) or abs(float(value)) > limit:
            return f"the literal {text or value} is outside the range of {dst}"
    return None


def is_bool(t) -> bool:
    return isinstance(t, Elementary) and t.kind == "bool"


def is_number(t) -> bool:
    return isinstance(t, Elementary) and (t.is_integer or t.is_real)


def qualified_only(unit_item) -> bool:
    """Whether a GVL carries {attribute 'qualified_only'} (a pragma in front of VAR_GLOBAL)."""
    comments = getattr(getattr(unit_item, "meta", None), "comments", None) or []
    return any("qualified_only" in str(c).replace(" ", "") and "attribute" in str(c)
               for c in comments)
