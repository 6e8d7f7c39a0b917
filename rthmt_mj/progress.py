"""Progress on one line of a terminal, wherever a user waits; silent when stderr is not a
terminal or ``CI`` is set, so logs and pipes stay clean."""
from __future__ import annotations

import os
import sys
import time


def interactive(stream=None) -> bool:
    stream = stream or sys.stderr
    return stream.isatty() and not os.environ.get("CI")


def _clock(seconds: float) -> str:
    seconds = max(0, int(round(seconds)))
    return f"{seconds // 60}:{seconds % 60:02d}" if seconds >= 60 else f"{seconds} s"


class Progress:
    """``done of total`` with elapsed time and, once something is done, the time left at the
    rate so far. ``stage(text)`` names what runs now."""

    def __init__(self, label: str, total: int, stream=None, enabled: bool | None = None,
                 estimate: bool = True):
        """``estimate``: show the time left (for steps of about equal length)."""
        self.label, self.total, self.estimate = label, total, estimate
        self.stream = stream or sys.stderr
        self.enabled = interactive(self.stream) if enabled is None else enabled
        self.start = time.perf_counter()
        self.done = 0
        self.counted_done = 0  # done by real work (not reused), for the rate
        self.text = ""
        self._width = 0

    def line(self) -> str:
        wall = time.perf_counter() - self.start
        parts = [f"{self.label}: {self.done}/{self.total}", f"{_clock(wall)}"]
        if self.estimate and 0 < self.counted_done and self.done < self.total:
            per = wall / self.counted_done
            parts.append(f"about {_clock(per * (self.total - self.done))} left")
        if self.text:
            parts.append(self.text)
        return ", ".join(parts)

    def _show(self) -> None:
        if not self.enabled:
            return
        text = self.line()
        pad = max(0, self._width - len(text))
        self._width = len(text)
        print("\r" + text + " " * pad, end="", file=self.stream, flush=True)

    def stage(self, text: str) -> None:
        self.text = text
        self._show()

    def advance(self, n: int = 1, reused: bool = False) -> None:
        self.done += n
        if not reused:
            self.counted_done += n
        self._show()

    def close(self) -> None:
        if self.enabled and self._width:
            print(file=self.stream, flush=True)
        self._width = 0
