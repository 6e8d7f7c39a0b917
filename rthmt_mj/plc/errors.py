"""PLC errors: compile-time (syntax, unsupported) and run-time (the PLC stops)."""
from ..errors import RthmtError


class PLCCompileError(RthmtError):
    def __init__(self, message: str, file: str | None = None, line: int | None = None,
                 column: int | None = None):
        self.file, self.line, self.column = file, line, column
        where = ":".join(str(p) for p in (file, line, column) if p is not None)
        super().__init__(f"{where}: {message}" if where else message)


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
