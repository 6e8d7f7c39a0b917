"""What the PLC reads: the carriage encoder (UDINT), drive counts (DINT), force rings (REAL)."""
from __future__ import annotations

import math
import warnings
from pathlib import Path

from ..diskcache import cache_folder, cached

UDINT_MOD = 1 << 32
CARRIAGE_BIT_M = 1e-6  # 1 um per bit [C.5]


def carriage_encoder_counts(surge_m: float) -> int:
    """Incremental encoder on the carriage as a wrapping UDINT that counts negative: moving in
    +x decrements it, so that ReadSurgePos [C.5] unwraps it at 2^32 - 1e6."""
    return (-int(math.floor(surge_m / CARRIAGE_BIT_M + 0.5))) % UDINT_MOD


def encoder_counts(position_m: float, bit_m: float, sign: int, low: int, modulus: int) -> int:
    """A floater encoder's counts at ``position_m`` (a rig package's [[coupled]] encoder_*):
    ``sign`` counts of ``bit_m`` per bit of travel, wrapped into the PLC type's range
    [low, low + modulus) (UDINT: [0, 2^32)). The thesis' LM10 is
    ``carriage_encoder_counts``: UDINT, 1 um, counting down [C.5]."""
    n = sign * int(math.floor(position_m / bit_m + 0.5))
    return (n - low) % modulus + low


def encoder_of(coupled):
    """``counts(position_m)`` of a [[coupled]] entry's encoder."""
    from .package import ENCODER_TYPES

    low, modulus = ENCODER_TYPES[coupled.encoder_type]
    bit, sign = coupled.encoder_bit_m, coupled.encoder_sign
    if (coupled.encoder_type, bit, sign) == ("UDINT", CARRIAGE_BIT_M, -1):
        return carriage_encoder_counts
    return lambda x: encoder_counts(x, bit, sign, low, modulus)


def position_from_counts(counts: int, coupled) -> float:
    """The inverse of ``encoder_of(coupled)`` (near zero: an unsigned count above half its
    range is a negative position)."""
    from .package import ENCODER_TYPES

    if (coupled.encoder_type, coupled.encoder_bit_m, coupled.encoder_sign) == (
            "UDINT", CARRIAGE_BIT_M, -1):
        return surge_from_counts(counts)
    low, modulus = ENCODER_TYPES[coupled.encoder_type]
    n = counts - modulus if low == 0 and counts >= modulus // 2 else counts
    return coupled.encoder_sign * n * coupled.encoder_bit_m


def surge_from_counts(counts: int) -> float:
    """The inverse, as ReadSurgePos computes it (valid for surge in (-4294 m, 1 m))."""
    if counts > UDINT_MOD - 1_000_000:
        return (UDINT_MOD - counts) * CARRIAGE_BIT_M
    return -counts * CARRIAGE_BIT_M


def _filter_cache_dir() -> Path | None:
    """Designed filters on disk: importing scipy.signal costs about 1 s of a run's start-up
    (issue 22), the design itself microseconds. $RTHMT_FILTER_CACHE if set ('off' disables
    it), else $XDG_CACHE_HOME/rthmt_mj/filters, else ~/.cache/rthmt_mj/filters."""
    return cache_folder("RTHMT_FILTER_CACHE", "filters")


def _design(order: int, cutoff_hz: float, cycle_s: float) -> list[tuple[float, ...]]:
    """Analog Bessel low-pass (magnitude-normalized at the cut-off), discretized exactly
    (zero-order hold) at the PLC cycle, as second-order sections (b0, b1, b2, a0, a1, a2)."""
    from scipy import signal

    zpk = signal.bessel(order, 2 * math.pi * cutoff_hz, btype="low", analog=True,
                        norm="mag", output="zpk")
    # Exact ZOH discretization, then second-order sections run in plain floats: the filter
    # runs every 1 ms cycle for two rings, where numpy's per-call overhead would dominate.
    ss = signal.cont2discrete(signal.zpk2ss(*zpk), cycle_s, method="zoh")[:4]
    with warnings.catch_warnings():
        # ZOH makes the numerator strictly proper; scipy warns about its ~1e-17 lead term.
        warnings.simplefilter("ignore", signal.BadCoefficients)
        sos = signal.zpk2sos(*signal.ss2zpk(*ss))
    return [tuple(float(v) for v in row) for row in sos]


def design_sos(order: int, cutoff_hz: float, cycle_s: float) -> list[tuple[float, ...]]:
    """_design's result, read from the filter cache when a previous process designed the same
    filter with the same scipy (floats stored by repr: read back bit for bit)."""
    import scipy  # the package alone: scipy.signal is imported only to design

    key = f"bessel-mag-zoh-o{order}-fc{cutoff_hz!r}-dt{cycle_s!r}-scipy{scipy.__version__}"
    try:
        rows = cached(_filter_cache_dir(), key, lambda: _design(order, cutoff_hz, cycle_s))
        return [tuple(float(v) for v in row) for row in rows]
    except (TypeError, ValueError):  # a damaged entry of the right key
        return _design(order, cutoff_hz, cycle_s)


def _sections(sos, state):
    """One sample through the second-order sections ``sos`` (transposed direct form II),
    their states in ``state``: a closure with the coefficients bound (the rings filter every
    1 ms cycle; the two sections of the 4th-order filter unrolled, the same arithmetic)."""
    if len(sos) == 2:
        (b0, b1, b2, _, a1, a2), (c0, c1, c2, _, d1, d2) = sos
        s1, s2 = state

        def two(u):
            y = b0 * u + s1[0]
            s1[0] = b1 * u - a1 * y + s1[1]
            s1[1] = b2 * u - a2 * y
            z = c0 * y + s2[0]
            s2[0] = c1 * y - d1 * z + s2[1]
            s2[1] = c2 * y - d2 * z
            return z
        return two

    def general(u):
        for (b0, b1, b2, _a0, a1, a2), st in zip(sos, state):
            y = b0 * u + st[0]
            st[0] = b1 * u - a1 * y + st[1]
            st[1] = b2 * u - a2 * y
            u = y
        return u
    return general


class ForceRing:
    """HBM MX840 channel: analog Bessel low-pass, 20 Hz cut-off, sampled at 100 Hz [6.2.7].

    The analog filter (4th order [assumption: the MX840's Bessel filters are 4th order]) is
    discretized exactly (zero-order hold) at the PLC cycle; the output holds between the 100 Hz
    samples, as the PLC sees a new value every 10 ms.
    """

    def __init__(self, cycle_s: float, cutoff_hz: float = 20.0, sample_hz: float = 100.0,
                 order: int = 4):
        sos = design_sos(order, cutoff_hz, cycle_s)
        self._sos = sos
        self._state = [[0.0, 0.0] for _ in self._sos]
        self._filter = _sections(sos, self._state)
        self._hold_cycles = max(1, int(round(1.0 / (sample_hz * cycle_s))))
        self._count = 0
        self.value_n = 0.0
        self.initialized = False

    def reset(self, force_n: float) -> None:
        """Start at steady state: the amplifier has been on before the test."""
        u = force_n
        for (b0, b1, b2, _a0, a1, a2), st in zip(self._sos, self._state):
            y = u * (b0 + b1 + b2) / (1.0 + a1 + a2)
            # transposed direct form II steady state
            st[0] = y - b0 * u
            st[1] = b2 * u - a2 * y
            u = y
        self.value_n = u
        self._count = 0
        self.initialized = True

    def update(self, force_n: float) -> float:
        if not self.initialized:
            self.reset(force_n)
        u = self._filter(force_n)
        if self._count == 0:
            self.value_n = u
        self._count += 1
        if self._count == self._hold_cycles:
            self._count = 0
        return self.value_n
