"""One front door for input files and the numbers in them.

Every file the tool reads goes through :func:`read_text` (or :func:`read_toml` for TOML), which
turns each way a file can be unusable into one :class:`InputError` naming the file:

    read_text(path, what="deck")          # str; missing, a directory, unreadable, too large,
                                          # binary (NUL bytes) or not UTF-8 (names the line)
    read_toml(path, what="campaign file") # dict; as read_text, plus TOML syntax (line, column)
                                          # and nesting deeper than MAX_DEPTH

A UTF-8 byte-order mark is dropped and CRLF line ends are accepted (harmless, as the TOML
spec says). Numbers are checked where they are parsed with :func:`number` (a value already
parsed: an int or float; a deck reader converts its text with ``float(text)`` inside a
``try`` and passes the float, or passes the text and gets "expected a number"):

    number(value, "bad.txt", "Diam", line=12, low=0, low_open=True, high=100)
    count(value, "bad.toml", "grid", high=MAX_RUNS)

Both return the value or raise InputError("bad.txt: line 12: key 'Diam': must be > 0, got -1").
A NaN is never accepted; an infinity only with ``allow_inf=True``. InputError is a ConfigError,
so the CLI prints it as one line with exit code 2 (docs/reference/exit-codes.md).
"""
from __future__ import annotations

import math
import tomllib
from pathlib import Path

from .errors import ConfigError

# A scenario, deck, campaign or ST program of this project is a few kB; 16 MB is far above any
# real input and still reads in well under a second.
MAX_BYTES = 16 * 1024 * 1024
# The deepest table a scenario uses is 2 levels ([rig], [random] {uniform = [..]} is 3);
# TOML's parser recurses per level and fails with RecursionError near 1000.
MAX_DEPTH = 32


class InputError(ConfigError):
    """An unusable input file or value; the message names the file (and line, key)."""

    def __init__(self, message: str, source: str | None = None, key: str | None = None,
                 line: int | None = None):
        if line is not None:
            message = f"line {line}: " + (f"key '{key}': " if key else "") + message
            key = None
        super().__init__(message, source, key)


def read_text(path: str | Path, what: str = "file", max_bytes: int = MAX_BYTES) -> str:
    """The text of ``path`` or an InputError saying why it cannot be used."""
    path = Path(path)
    src = str(path)
    try:
        if path.is_dir():
            raise InputError(f"is a directory, not a {what}", src)
        with open(path, "rb") as handle:
            data = handle.read(max_bytes + 1)
    except FileNotFoundError:
        raise InputError(f"{what} not found", src) from None
    except IsADirectoryError:
        raise InputError(f"is a directory, not a {what}", src) from None
    except PermissionError:
        raise InputError(f"cannot read the {what}: permission denied", src) from None
    except OSError as exc:
        raise InputError(f"cannot read the {what}: {exc.strerror or exc}", src) from None
    if len(data) > max_bytes:
        raise InputError(f"too large for a {what} (more than {max_bytes // (1024 * 1024)} MB)",
                         src)
    if b"\x00" in data:
        line = data[:data.index(b"\x00")].count(b"\n") + 1
        raise InputError(f"a binary file, not a {what} (a NUL byte)", src, line=line)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data[:exc.start].count(b"\n") + 1
        raise InputError(f"not UTF-8 text (byte 0x{data[exc.start]:02x}); save the {what} "
                         "as UTF-8", src, line=line) from None
    return text.removeprefix("\ufeff")


def _depth(value, level: int = 0) -> int:
    if level > MAX_DEPTH:
        return level
    if isinstance(value, dict):
        return max((_depth(v, level + 1) for v in value.values()), default=level + 1)
    if isinstance(value, list):
        return max((_depth(v, level + 1) for v in value), default=level + 1)
    return level


def loads_toml(text: str, source: str) -> dict:
    """Parse TOML text; syntax errors name the line, deep nesting is refused."""
    try:
        table = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        # tomllib's message already carries "(at line L, column C)".
        raise InputError(f"TOML syntax error: {exc}", source) from None
    except RecursionError:
        raise InputError(f"nested more than {MAX_DEPTH} levels deep", source) from None
    if _depth(table) > MAX_DEPTH:
        raise InputError(f"nested more than {MAX_DEPTH} levels deep", source)
    return table


def read_toml(path: str | Path, what: str = "TOML file") -> dict:
    return loads_toml(read_text(path, what), str(path))


def number(value, source: str | None, key: str | None = None, *, line: int | None = None,
           low: float | None = None, high: float | None = None, low_open: bool = False,
           allow_inf: bool = False) -> float:
    """``value`` as a float, finite (unless ``allow_inf``) and within [low, high] (low
    exclusive with ``low_open``); otherwise an InputError naming source, line and key."""
    if isinstance(value, (bool, str, bytes)):  # TOML strings are not numbers
        raise InputError(f"expected a number, got {value!r}", source, key, line)
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise InputError(f"expected a number, got {value!r}", source, key, line) from None
    if math.isnan(x) or (math.isinf(x) and not allow_inf):
        raise InputError(f"must be a finite number, got {value!r}", source, key, line)
    if low is not None and (x <= low if low_open else x < low):
        raise InputError(f"must be {'>' if low_open else '>='} {low:g}, got {value!r}",
                         source, key, line)
    if high is not None and x > high:
        raise InputError(f"must be <= {high:g}, got {value!r}", source, key, line)
    return x


def count(value, source: str | None, key: str | None = None, *, line: int | None = None,
          low: int = 0, high: int | None = None) -> int:
    """``value`` as an integer count within [low, high], or an InputError."""
    if isinstance(value, bool) or not isinstance(value, int):
        raise InputError(f"expected an integer, got {value!r}", source, key, line)
    if value < low:
        raise InputError(f"must be >= {low}, got {value}", source, key, line)
    if high is not None and value > high:
        raise InputError(f"must be <= {high}, got {value}", source, key, line)
    return value
