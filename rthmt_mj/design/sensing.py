"""The surge the FEM is sent when the floater is tracked optically: the design check's model
of the tracker's frames and the PLC's filter (rthmt_mj/rig/optical.py, FB_PoseFilter.st).

The FEM moves its coupled points with the surge the PLC sends, not with the floater's own.
From the encoder (read every cycle) the two are the same but for a cycle's delay. From the
tracker they are the floater's position captured at the frame rate, with the frame's
latency and noise, held until the next frame arrives and low-passed by FB_PoseFilter: a
staircase smoothed into a ripple at the frame rate and its harmonics. The lines answer that
ripple with their high-frequency stiffness (their mass and drag: on the 2-line deck at
lambda 60, |K| at 25 Hz on the rig is two orders above the static K), so the FEM's force
carries a frame-rate component the floater's own motion does not explain
(docs/explanation/design-check.md: rthmt_in_water's peak is 6.54 N tracked, 3.95 N from the encoder).

Modelled: capture every 1 / frame_rate_hz, the frame's mean latency (half the exposure,
processing, network, half the jitter; arrival rounded up to a PLC cycle), its position noise
(noise_mm, Gaussian), the hold, the first-order low-pass (filter_cutoff_hz). Not modelled:
dropouts, outliers and the gate that rejects them (rare: 0.1 per second each by default).
"""
from __future__ import annotations

import math

import numpy as np

from ..loop.tracking import TRACKER_STREAM
from ..rig.optical import uses_tracking
from ..rig.package import in_water

HARMONICS = 4  # the frame rate's harmonics at which the lines' K is taken


def tracked(s) -> bool:
    return uses_tracking(s.tracking, in_water(s.rig))


def ripple_m(s, t_s: np.ndarray, x_m: np.ndarray) -> np.ndarray:
    """What the tracker adds to the surge the PLC sends for a floater moving ``x_m`` at times
    ``t_s`` (model scale): its filtered frames less the same filter on the floater's path
    delayed by the frames' mean delay (latency and half a frame), i.e. the frame-rate ripple
    and the noise; zeros from the encoder. Tapered to zero over a frame at each end so that
    the lines' high-frequency K does not see the series' ends as steps."""
    if not tracked(s):
        return np.zeros_like(x_m)
    cfg, dt = s.tracking, s.cycle_s
    t = np.arange(0.0, t_s[-1] + 0.5 * dt, dt)
    x = np.interp(t, t_s, x_m)
    period = 1.0 / cfg.frame_rate_hz
    capture = np.arange(int(t[-1] / period) + 1) * period
    latency = 0.5 * cfg.exposure_s + cfg.processing_s + cfg.network_s + 0.5 * cfg.jitter_s
    arrival = np.ceil((capture + latency) / dt - 1e-9) * dt
    rng = np.random.default_rng([s.seed, TRACKER_STREAM])
    value = np.interp(capture, t, x) + rng.normal(0.0, cfg.noise_mm * 1e-3, len(capture))
    newest = np.searchsorted(arrival, t + 1e-9, side="right") - 1
    held = np.where(newest >= 0, value[np.maximum(newest, 0)], 0.0)
    smooth = np.interp(t - (latency + 0.5 * dt + 0.5 * period), t, x)
    smooth[newest < 0] = 0.0
    r = _low_pass(cfg, dt, held - smooth)
    n = int(round(period / dt))
    ramp = 0.5 * (1 - np.cos(np.pi * np.arange(n) / n))
    r[:n] *= ramp
    r[-n:] *= ramp[::-1]
    return np.interp(t_s, t, r)


def _low_pass(cfg, dt: float, x: np.ndarray) -> np.ndarray:
    """FB_PoseFilter's first-order low-pass (linear: the ripple's share passes it alone)."""
    if not cfg.filter:
        return x
    from scipy.signal import lfilter

    a = 1.0 - math.exp(-2.0 * math.pi * cfg.filter_cutoff_hz * dt)
    return lfilter([a], [1.0, a - 1.0], x)


def ripple_freqs_hz(s, hi_cap_hz: float) -> np.ndarray:
    """Where the lines' K is taken for the ripple (model scale): the frame rate's harmonics
    and, below, a quarter and a half of it (the held noise is broadband), up to ``hi_cap_hz``."""
    f = s.tracking.frame_rate_hz * np.array([0.25, 0.5, *range(1, HARMONICS + 1)])
    return f[f <= hi_cap_hz]
