"""Exceptions that the CLI turns into one clear line and a non-zero exit."""


class RthmtError(Exception):
    """Base class: an error a user can act on (bad input, a fault in a run)."""


class ConfigError(RthmtError):
    """Bad scenario or parameter input; the message names the file and key or line."""

    def __init__(self, message: str, source: str | None = None, key: str | None = None):
        self.source = source
        self.key = key
        where = ""
        if source:
            where += f"{source}: "
        if key:
            where += f"key '{key}': "
        super().__init__(where + message)
