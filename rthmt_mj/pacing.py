"""Pacing a loop to the wall clock: the real-time twin and the ADS bridge."""
from __future__ import annotations

import os
import time

from .errors import ConfigError


class Pacer:
    """``tick()`` once per period: sleeps until the next deadline (never spins: on two cores
    a spinning loop starves its peer process or an ADS server thread). A loop more than
    ``slack_s`` late carries on from now instead of racing to catch up, as a PLC task would;
    ``tick`` then returns True."""

    # a cycle that starts more than this after its deadline counts as late in ``stats`` (the
    # load target of issue 36: at most 0.1 % of 1 ms cycles more than 0.5 ms late) [choice]
    LATE_S = 0.0005

    def __init__(self, period_s: float, slack_s: float = 0.0):
        self.period_s = period_s
        self.slack_s = slack_s
        self.deadline = time.perf_counter() + period_s
        self.cycles = self.late = self.overruns = 0
        self.max_late_s = 0.0

    def stats(self) -> dict:
        """Cycles paced, how many started more than LATE_S after their deadline, how many
        were so late that the loop carried on from now (an overrun), the worst lateness."""
        return {"cycles": self.cycles, "late_over_0_5_ms": self.late,
                "late_fraction": self.late / self.cycles if self.cycles else 0.0,
                "overruns": self.overruns, "max_late_ms": 1e3 * self.max_late_s}

    def tick(self) -> bool:
        now = time.perf_counter()
        behind = now - self.deadline
        self.cycles += 1
        if behind > self.LATE_S:
            self.late += 1
        if behind > self.max_late_s:
            self.max_late_s = behind
        late = behind > self.slack_s
        self.overruns += late
        if late:
            self.deadline = now
        elif self.deadline > now:
            time.sleep(self.deadline - now)
        self.deadline += self.period_s
        return late


def pin_cpu(cpu: int | None, what: str = "--cpu") -> None:
    """Run this process (and the threads it starts from now on) on one CPU. Processes that
    answer each other over loopback on the same CPU hand over in ~20 us; across CPUs every
    wake-up is an inter-processor interrupt, ~100 us on a virtual machine (README,
    Benchmarks)."""
    if cpu is None:
        return
    try:
        os.sched_setaffinity(0, {cpu})
    except (OSError, ValueError) as exc:
        raise ConfigError(f"cannot run on CPU {cpu} (this machine has {os.cpu_count()}): {exc}",
                          "<command line>", what) from None
