"""PLC errors: compile-time (syntax, TwinCAT's compile errors, unsupported constructs) and
run-time faults (the PLC stops, its outputs go to their safe values)."""
from __future__ import annotations

from functools import lru_cache

from ..errors import RthmtError


def _file_lines(file: str) -> tuple[str, ...]:
    """The file's lines, cached by path, size and modification time (a file rewritten in
    place must not show its old lines under an error)."""
    import os

    try:
        st = os.stat(file)
    except OSError:
        return ()
    return _read_lines(file, st.st_size, st.st_mtime_ns)


@lru_cache(maxsize=64)
def _read_lines(file: str, size: int, mtime_ns: int) -> tuple[str, ...]:
    try:
        with open(file, encoding="utf-8-sig", errors="replace") as fh:
            return tuple(fh.read().splitlines())
    except OSError:
        return ()


def source_context(file: str | None, line: int | None, column: int | None) -> str:
    """The source line and a caret under the column, as compilers print them ('' if unknown)."""
    if not file or not line:
        return ""
    lines = _file_lines(file)
    if not 1 <= line <= len(lines):
        return ""
    text = lines[line - 1].replace("\t", " ")
    caret = " " * (max(column or 1, 1) - 1) + "^"
    return f"\n    {text}\n    {caret}"


class PLCCompileError(RthmtError):
    """``file:line:column: message``, then the source line with a caret under the column (the
    first line alone is the error; the two after it only show where)."""

    def __init__(self, message: str, file: str | None = None, line: int | None = None,
                 column: int | None = None):
        self.file, self.line, self.column = file, line, column
        self.message = message
        where = ":".join(str(p) for p in (file, line, column) if p is not None)
        text = f"{where}: {message}" if where else message
        super().__init__(text + source_context(file, line, column))

    @property
    def first_line(self) -> str:
        return str(self).split("\n", 1)[0]


class PLCRuntimeError(RthmtError):
    """Raised inside a scan (division by zero, array bound violation); the runtime stops the
    PLC, puts the outputs in their safe state and reports the ST file and line."""

    def __init__(self, message: str):
        self.plc_message = message
        self.file: str | None = None
        self.line: int | None = None
        super().__init__(message)

    def locate(self, file: str | None, line: int | None) -> "PLCRuntimeError":
        self.file, self.line = file, line
        where = f"{file}:{line}: " if file else ""
        self.args = (f"{where}PLC exception: {self.plc_message}",)
        return self


class PlcFault(PLCRuntimeError):
    """What stopped the PLC when the cause is not a PLC exception of the ST itself: a cycle
    watchdog overrun, a stack overflow, or any other error inside a scan. ``PLC.fault`` holds
    one of these (or a PLCRuntimeError); ``PLC.stopped`` is then True and the outputs are safe.
    """


class PLCWarning:
    """What TwinCAT reports as a warning (its static analysis SAnnnn, or a compiler warning
    Cnnnn) for ST that builds: ``file:line:column: warning CODE: message``. ``rthmt plc run
    --strict`` and ``rig check --strict`` refuse a project with any."""

    __slots__ = ("code", "message", "file", "line", "column")

    def __init__(self, code: str, message: str, file: str | None = None,
                 line: int | None = None, column: int | None = None):
        self.code, self.message = code, message
        self.file, self.line, self.column = file, line, column

    def __str__(self) -> str:
        where = ":".join(str(p) for p in (self.file, self.line, self.column) if p is not None)
        return f"{where}: warning {self.code}: {self.message}" if where else \
            f"warning {self.code}: {self.message}"

    def __eq__(self, other):
        return isinstance(other, PLCWarning) and str(self) == str(other)

    def __hash__(self):
        return hash(str(self))

    def as_error(self) -> PLCCompileError:
        return PLCCompileError(f"{self.code}: {self.message} (an error with --strict)",
                               self.file, self.line, self.column)
