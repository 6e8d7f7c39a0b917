"""Tc2_Standard's string functions and the conversions to and from STRING, as the generated
code calls them (STD.s_len, STD.to_string, ...).

Sources, and the twin's choices where they are silent:
    Tc2_Standard (Infosys tcplclibstandard; CODESYS Standard library "String Functions", the
    library Tc2_Standard is): every input and result is STRING(255) ("max. 255 characters. If
    the result doesn't fit into these 255 bytes, it will be silently truncated"): an argument
    is cut to 255 characters, a result too. Positions count from 1 ("POS = 1 is the first
    character", WMID):
        LEN(STR)                 the number of characters
        LEFT(STR, SIZE)          the first SIZE characters;  RIGHT(STR, SIZE) the last SIZE
        MID(STR, LEN, POS)       LEN characters from position POS: MID('SUSI', 2, 2) = 'US'
        CONCAT(STR1, STR2)       STR1STR2: CONCAT('SUSI', 'WILLI') = 'SUSIWILLI'
        INSERT(STR1, STR2, POS)  STR2 after the POS-th character of STR1:
                                 INSERT('SUSI', 'XY', 2) = 'SUXYSI'
        DELETE(STR, LEN, POS)    LEN characters from POS removed: DELETE('SUXYSI', 2, 3) = 'SUSI'
        REPLACE(STR1, STR2, L, P) L characters from P replaced by STR2:
                                 REPLACE('SUXYSI', 'K', 2, 2) = 'SKYSI'
        FIND(STR1, STR2)         the position of STR2's first occurrence in STR1, 0 if none:
                                 FIND('abcdef', 'de') = 4
    The pages do not say what a size or position outside the string gives: the twin takes
    the part inside the string (a negative size is 0, a position below 1 is 1 for MID, DELETE,
    REPLACE, 0 for INSERT; beyond the end is the end), and FIND of an empty STR2 is 0.
    Conversions (Infosys tc3_plc_intro "REAL/LREAL_TO_<type>", "BOOL_TO_<type>",
    "STRING_TO_<type>", "TIME_TO_<type>"): BOOL_TO_STRING gives 'TRUE'/'FALSE'; an integer its
    decimal digits; REAL/LREAL "the total number of digits is limited to 16" (the twin:
    the shortest text that reads back as the same REAL, for an LREAL the shortest of up to
    16 significant digits; an exponent as Python writes it, '1e+20', not verified on a
    target); TIME 'T#1s500ms' (zero parts left out, T#0ms for zero). STRING_TO_<type> reads
    the text as the type's literal ('TRUE', '123', '16#FF', '1.5', 'T#1s'); a text that is
    no such literal gives 0 (FALSE, 0.0, T#0ms) - the pages do not say, the twin's choice.
"""
from __future__ import annotations

import math
import re
import struct

from .types import STRING_FUNCTION_LENGTH as _N

_F32 = struct.Struct("<f")


def _s(text) -> str:
    return str(text)[:_N]


def s_len(text) -> int:
    return len(_s(text))


def s_left(text, size: int) -> str:
    return _s(text)[:max(int(size), 0)]


def s_right(text, size: int) -> str:
    size = max(int(size), 0)
    return _s(text)[-size:] if size else ""


def s_mid(text, size: int, pos: int) -> str:
    start = max(int(pos), 1) - 1
    return _s(text)[start:start + max(int(size), 0)]


def s_concat(a, b) -> str:
    return (_s(a) + _s(b))[:_N]


def s_insert(a, b, pos: int) -> str:
    a = _s(a)
    k = min(max(int(pos), 0), len(a))
    return (a[:k] + _s(b) + a[k:])[:_N]


def s_delete(text, size: int, pos: int) -> str:
    text = _s(text)
    start = max(int(pos), 1) - 1
    return text[:start] + text[start + max(int(size), 0):]


def s_replace(a, b, size: int, pos: int) -> str:
    a = _s(a)
    start = max(int(pos), 1) - 1
    return (a[:start] + _s(b) + a[start + max(int(size), 0):])[:_N]


def s_find(a, b) -> int:
    b = _s(b)
    return _s(a).find(b) + 1 if b else 0


# ---------------------------------------------------------------- conversions
def _real_text(x: float, bits: int) -> str:
    if math.isnan(x):
        return "NaN"
    if math.isinf(x):
        return "INF" if x > 0 else "-INF"
    if bits == 32:
        for digits in range(1, 10):  # the shortest that reads back as the same single
            text = f"{x:.{digits}g}"
            if _F32.unpack(_F32.pack(float(text)))[0] == x:
                return text
        return f"{x:.9g}"
    for digits in range(1, 17):
        text = f"{x:.{digits}g}"
        if float(text) == x:
            return text
    return f"{x:.16g}"


def time_text(ms: int) -> str:
    ms = int(ms)
    if ms == 0:
        return "T#0ms"
    parts = []
    for unit, size in (("d", 86_400_000), ("h", 3_600_000), ("m", 60_000), ("s", 1000),
                       ("ms", 1)):
        n, ms = divmod(ms, size)
        if n:
            parts.append(f"{n}{unit}")
    return "T#" + "".join(parts)


def to_string(value, src: str) -> str:
    """<src>_TO_STRING of ``value`` (src: the operand's elementary type name)."""
    if src == "BOOL":
        return "TRUE" if value else "FALSE"
    if src in ("REAL", "LREAL", "ANY_REAL"):
        return _real_text(float(value), 32 if src == "REAL" else 64)
    if src == "TIME":
        return time_text(value)
    return str(int(value))


_TIME_PART = re.compile(r"(\d+(?:\.\d+)?)(ms|d|h|m|s)", re.IGNORECASE)
_SCALE = {"d": 86_400_000, "h": 3_600_000, "m": 60_000, "s": 1000, "ms": 1}


def string_to(text, dst: str):
    """STRING_TO_<dst>: the text read as a literal of ``dst`` (0 where it is none)."""
    t = str(text).strip().replace("_", "")
    if dst == "BOOL":
        return t.upper() == "TRUE" or t == "1"
    if dst == "TIME":
        body = re.sub(r"(?i)^(T|TIME)#", "", t)
        ms = sum(float(n) * _SCALE[u.lower()] for n, u in _TIME_PART.findall(body))
        return int(round(ms))
    typed = re.fullmatch(r"(?:[A-Za-z]+#)?(2|8|16)#([0-9A-Fa-f]+)", t)
    try:
        if typed:
            return int(typed.group(2), int(typed.group(1)))
        t = re.sub(r"^[A-Za-z]+#", "", t)  # INT#5, REAL#1.5
        if dst in ("REAL", "LREAL"):
            return float(t)
        return int(t)
    except ValueError:
        return 0.0 if dst in ("REAL", "LREAL") else 0
