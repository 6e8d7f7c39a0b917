"""The design check's limits (``design.*`` scenario keys): where a line turns from pass to
warn to fail. The thesis gives none of them; each is a choice, stated beside it, that a lab
sets to its own margins (docs/explanation/design-check.md)."""
from __future__ import annotations

from dataclasses import dataclass

from ..config import field, positive


def _above_one(value: float) -> str | None:
    return None if value > 1.0 else "must be > 1"


def _count(low: int, high: int):
    def check(value: int) -> str | None:
        return None if low <= value <= high else f"must be {low}-{high}"
    return check


def _fraction(value: float) -> str | None:
    return None if 0.0 < value <= 1.0 else "must be in (0, 1]"


@dataclass(frozen=True)
class DesignConfig:
    # Springs against the mooring (thesis 8.3, 9): the passive rig has the moored floater's
    # natural period only when the springs' stiffness is the mooring's; a factor 2 either way
    # moves that period by 41 % and the drive corrects the rest [choice]; at a factor 5 the
    # drive carries nearly all of the force (softening, or stiffening, 80 % of it) [choice].
    stiffness_ratio_warn: float = field(2.0, check=_above_one, doc="[choice] springs/mooring")
    stiffness_ratio_fail: float = field(5.0, check=_above_one, doc="[choice] springs/mooring")
    # An expected peak above this fraction of its limit (a stroke, a force, the I2t state)
    # warns, above the limit fails [choice: 80 %, the linear estimate's own scatter, see
    # docs/explanation/design-check.md for its error against the twin].
    limit_warn_fraction: float = field(0.8, check=_fraction, doc="[choice]")
    # Carriage friction over the mooring force's amplitude: the PLC does not see it, so it is
    # an error in the force on the floater [choice: 10 % warns, 50 % fails; thesis 8.1 found
    # the 3.4 N of table 8.1 'highly damped' the rig].
    friction_ratio_warn: float = field(0.1, check=_fraction, doc="[choice]")
    friction_ratio_fail: float = field(0.5, check=_fraction, doc="[choice]")
    # The floater's mass over the stability model's critical mass: below 1 the linear model
    # runs away; below this it may, since the model's critical mass is up to 61 % below the
    # twin's at short latencies (docs/VALIDATION.md L-09) [choice: 2].
    mass_margin_warn: float = field(2.0, check=_above_one, doc="[choice] see VALIDATION L-09")
    # Extra loop delay the floater stands before the model runs away: less than one link
    # step warns [choice: 8 ms, the thesis' link step 6.2.6].
    delay_margin_warn_s: float = field(0.008, check=positive, doc="[choice] one link step")
    # The stability model's band, model scale: K(i w) of the FEM at this many frequencies
    # 0.5-20 Hz (rthmt_mj/design/stability.py uses 100; each is one forced-motion FEM run)
    band_points: int = field(100, check=_count(4, 400), doc="frequencies of K(i w) for the critical mass")
    # The forced response's K(i w): this many frequencies across the forcing band
    forcing_points: int = field(8, check=_count(2, 50), doc="frequencies of K(i w) for the strokes")
