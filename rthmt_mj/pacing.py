"""Pacing a loop to the wall clock: the real-time twin and the ADS bridge."""
from __future__ import annotations

import time


class Pacer:
    """``tick()`` once per period: sleeps until the next deadline (never spins: on two cores
    a spinning loop starves its peer process or an ADS server thread). A loop more than
    ``slack_s`` late carries on from now instead of racing to catch up, as a PLC task would;
    ``tick`` then returns True."""

    def __init__(self, period_s: float, slack_s: float = 0.0):
        self.period_s = period_s
        self.slack_s = slack_s
        self.deadline = time.perf_counter() + period_s

    def tick(self) -> bool:
        now = time.perf_counter()
        late = now - self.deadline > self.slack_s
        if late:
            self.deadline = now
        elif self.deadline > now:
            time.sleep(self.deadline - now)
        self.deadline += self.period_s
        return late
