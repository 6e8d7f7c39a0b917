"""The settings of the hull's motion chain in the PLC (rigs/hull/plc/ReadMotion.st,
FB_SurgeFusion.st), model scale, SI units: the optical tracker (rig/optical.py) and the IMU
(rig/imu.py) fused by a third-order observer (issue 32). Each is a key with its source.
"""
from __future__ import annotations

from dataclasses import dataclass

from ..config import field, non_negative, positive
from .imu import ImuConfig
from .optical import TrackingConfig


@dataclass(frozen=True)
class FusionConfig:
    # the crossover between the tracker (below) and the IMU (above): far above the hull's
    # surge (period ~29 s model, 0.035 Hz) so the slow motion is the tracker's, far below the
    # 25 Hz frames so the staircase and the noise are the IMU's; at 0.5 Hz the accelerometer
    # bias (0.5 mg) would give 0.5 mm without its state (b / w^2), which the bias state
    # removes [choice]
    bandwidth_hz: float = field(0.5, check=positive, doc="[choice] observer's triple pole")
    pitch_crossover_hz: float = field(0.2, check=positive,
                                      doc="[choice] gyro above, the tracker's pitch below")
    max_residual_mm: float = field(2.0, check=positive,
                                   doc="[assumption] as FB_PoseFilter's (tracking.*)")
    gate_m: float = field(0.01, check=positive,
                          doc="[assumption] largest innovation of a good frame")
    hold_frames: float = field(1.5, check=non_negative,
                               doc="[assumption] as tracking.hold_frames")


def frame_latency_s(tracking: TrackingConfig, cycle_s: float) -> float:
    """The frames' mean latency, capture to the PLC (rig/optical.py's model without the
    half frame of hold): what the observer looks back over."""
    return (0.5 * tracking.exposure_s + tracking.processing_s + tracking.network_s
            + 0.5 * tracking.jitter_s + 0.5 * cycle_s)


def imu_delay_s(imu: ImuConfig, cycle_s: float) -> float:
    """The IMU's mean delay in the PLC: its latency, half a sample (the process image holds
    a sample until the next) and half a cycle (arrival rounded up to a cycle)."""
    return imu.latency_s + 0.5 / imu.rate_hz + 0.5 * cycle_s


def fusion_settings(cfg: FusionConfig, tracking: TrackingConfig, imu: ImuConfig,
                    cycle_s: float, program: str = "ReadMotion") -> dict:
    """ReadMotion's settings (PLC symbol -> value)."""
    import math

    frame_cycles = 1.0 / (tracking.frame_rate_hz * cycle_s)
    return {
        f"{program}.fBandwidth_Hz": cfg.bandwidth_hz,
        f"{program}.fPitchCrossover_Hz": cfg.pitch_crossover_hz,
        f"{program}.fFrameLatency_s": frame_latency_s(tracking, cycle_s),
        f"{program}.fImuLatency_s": imu_delay_s(imu, cycle_s),
        f"{program}.fMaxResidual_mm": cfg.max_residual_mm,
        f"{program}.fGate_m": cfg.gate_m,
        f"{program}.nHoldCycles": int(math.ceil(cfg.hold_frames * frame_cycles)),
    }
