"""The decay's hand (issue 37: per coupled DOF): it grips the floater at the release step,
pulls it out slowly along the DOF's axis (so the FEM follows), holds it 1 s and lets go. The
loop (rthmt_mj/loop/hybrid.py) puts its force on the twin's floater; the numerical reference
(rthmt_mj/loop/reference.py GrippedMass) on its point mass, so both see the same pull."""
from __future__ import annotations

from ..errors import ConfigError

HOLD_S = 1.0  # the hand holds the pull this long before it lets go


class Hand:
    """A stiff, damped grip moving on a smooth step from ``x0_m`` by ``offset_m`` over
    ``pull_s`` from ``start_s``, held, then let go at ``release_s``."""

    def __init__(self, x0_m: float, offset_m: float, start_s: float, pull_s: float,
                 mass_kg: float):
        self.x0, self.offset, self.start, self.pull = x0_m, offset_m, start_s, pull_s
        self.release_s = start_s + pull_s + HOLD_S
        # grip 200 N/m and 20 N s/m per kg of floater (3000 N/m, 300 N s/m at 15 kg): the
        # same stiff, well damped hold for the carriage and for the hull
        self.k, self.c = 200.0 * mass_kg, 20.0 * mass_kg

    def force(self, t: float, x: float, v: float) -> float:
        if t >= self.release_s:
            return 0.0
        u = min(max((t - self.start) / self.pull, 0.0), 1.0)
        target = self.x0 + self.offset * (3 * u * u - 2 * u ** 3)  # smooth step
        v_target = self.offset * 6 * u * (1 - u) / self.pull if u < 1 else 0.0
        return self.k * (target - x) + self.c * (v_target - v)


def decay_pulls(s, n_dof: int) -> list:
    """The hand's pull per coupled DOF (rthmt.decay_release_dof_m, else decay_release_m on
    the first)."""
    per = list(s.rthmt.decay_release_dof_m)
    if per:
        if len(per) != n_dof:
            raise ConfigError(f"{len(per)} pulls for {n_dof} coupled degrees of freedom", None,
                              "rthmt.decay_release_dof_m")
        return [float(p) for p in per]
    return [s.rthmt.decay_release_m] + [0.0] * (n_dof - 1)
