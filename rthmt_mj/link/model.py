"""The link between the PLC and the FEM (the rig's HLA/Java program), as an explicit model.

Every ``step_s`` of model time the surge is taken from the PLC and the FEM advances one link
step in ``substeps`` sub-steps; each sub-step's force is published and reaches the PLC after
``latency_s`` plus a uniform jitter of +-``jitter_s``, rounded up to the next PLC cycle. The
PLC holds the last value that arrived (zero-order hold). A published value is lost with
probability ``drop_probability`` and comes ``late_s`` later with probability
``late_probability``. Faults: from ``fault_time_s`` on, ``fault = "lost"`` delivers nothing
more (a lost link), ``"frozen"`` repeats the last value, ``"nan"`` delivers NaN.

Defaults reproduce thesis 8.2.3: with the 8 ms link step in two 4 ms FEM sub-steps and 1 ms
of jitter, the PLC sees the force change stepwise, holding 3 to 6 cycles, 4 on average.
"""
from __future__ import annotations

import heapq
import math
from dataclasses import dataclass

import numpy as np

from ..config import field, non_negative, one_of, positive


@dataclass(frozen=True)
class LinkConfig:
    step_s: float = field(0.008, check=positive, doc="[6.2.6] HLA/Java step, model time")
    substeps: int = field(2, doc="FEM sub-steps per link step, each published [assumption]")
    # the link's own predictor inside a link step (issue 17): "linear" moves the coupled
    # points of sub-step j to x + v j h, v the backward difference over the link step (the
    # twin's choice from the first landing to the chatter fix); "hold" gives every sub-step
    # the surge as sent; "smooth" (the default) reaches the same point at the link step's end
    # as "linear", at the velocity v, on the cubic from where and how fast the last sub-step
    # left the coupled points (C1 through the link steps). The Java side sends RIFLEX the
    # position only (appendix D.2: myBodyVel and myBodyAcc are 0), so the sub-steps are the
    # twin's own construction [6.2.6 gives one RIFLEX step per 8 ms, table 6.1]; with
    # "linear" the path jumps by 4 a h^2 at each link step and its velocity by 2 a h, which
    # the top chain element's EA / L (8.6e7 N/m) turns into a force alternating from sub-step
    # to sub-step (+-0.3 N model scale in rthmt_regular) and the mooring drive into +-900 N at
    # 125 Hz, where the full-scale RIFLEX output had no noise issues [5.2.11] and the restoring
    # force used in RTHMT was smooth [6.2.6] (docs/explanation/compensation.md)
    substep_prediction: str = field("smooth", check=one_of("smooth", "linear", "hold"),
                                    doc="smooth | linear | hold: the FEM's surge inside a "
                                        "link step")
    latency_s: float = field(0.002, check=non_negative, doc="[assumption] FEM + transport")
    jitter_s: float = field(0.001, check=non_negative, doc="[assumption] fits 8.2.3's 3-6 ms")
    drop_probability: float = field(0.0, check=non_negative)
    late_probability: float = field(0.0, check=non_negative)
    late_s: float = field(0.004, check=non_negative)
    fault: str = field("none", check=one_of("none", "lost", "frozen", "nan"))
    fault_time_s: float = field(math.inf)


class Link:
    """Schedules published FEM forces for delivery to the PLC."""

    def __init__(self, cfg: LinkConfig, cycle_s: float, rng: np.random.Generator):
        if cfg.substeps < 1:
            raise ValueError("link.substeps must be >= 1")
        self.cfg = cfg
        self.cycle_s = cycle_s
        self.rng = rng
        self._queue: list[tuple[int, int, float, float]] = []  # (cycle due, seq, value, sent)
        self._seq = 0
        self.last_value = 0.0
        self.last_sent_s = 0.0
        self.delivered = 0
        self.dropped = 0
        self.delays_s: list[float] = []

    def publish(self, value: float, sent_s: float) -> None:
        cfg = self.cfg
        if sent_s >= cfg.fault_time_s:
            if cfg.fault == "lost":
                return
            if cfg.fault == "frozen":
                value = self.last_value
            elif cfg.fault == "nan":
                value = math.nan
        if cfg.drop_probability and self.rng.random() < cfg.drop_probability:
            self.dropped += 1
            return
        delay = cfg.latency_s
        if cfg.jitter_s:
            delay += self.rng.uniform(-cfg.jitter_s, cfg.jitter_s)
        if cfg.late_probability and self.rng.random() < cfg.late_probability:
            delay += cfg.late_s
        delay = max(delay, 0.0)
        due = int(math.ceil((sent_s + delay) / self.cycle_s - 1e-9))
        self._seq += 1
        heapq.heappush(self._queue, (due, self._seq, value, sent_s))

    def deliver(self, cycle: int) -> tuple[float, bool]:
        """The value the PLC holds at ``cycle`` and whether a new one arrived."""
        new = False
        q = self._queue
        while q and q[0][0] <= cycle:
            due, _, value, sent = heapq.heappop(q)
            self.last_value = value
            self.last_sent_s = sent
            self.delays_s.append(due * self.cycle_s - sent)
            self.delivered += 1
            new = True
        return self.last_value, new

    def reset(self, value: float) -> None:
        self._queue.clear()
        self.last_value = value
