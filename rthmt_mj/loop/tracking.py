"""The optical tracker in the loop: its settings into the PLC, its frames into the %I* image
every cycle, and its share of the loop delay (rthmt_mj/rig/optical.py, ReadTracking.st)."""
from __future__ import annotations

import math

import numpy as np

from ..rig.package import in_water
from ..rig.optical import (OpticalTracker, TrackingConfig, frame_delay_s, process_image,
                           uses_tracking)

# the tracker draws from its own stream, so that switching the sensor leaves the link's
# jitter and the rig's scatter as they were (a comparison changes one thing)
TRACKER_STREAM = 21


def hold_cycles(cfg: TrackingConfig, cycle_s: float) -> int:
    """The PLC cycles without a good frame before the tracker's hold flag."""
    return int(math.ceil(cfg.hold_frames / (cfg.frame_rate_hz * cycle_s)))


def trip_cycles(cfg: TrackingConfig, cycle_s: float) -> int:
    """The PLC cycles on hold before the trip (cause 9)."""
    return int(math.ceil(cfg.trip_after_s / cycle_s))


def filter_delay_s(cfg: TrackingConfig) -> float:
    """Low-frequency delay of the first-order low-pass, 1 / (2 pi f_c); 0 when it is off."""
    return 1.0 / (2.0 * math.pi * cfg.filter_cutoff_hz) if cfg.filter else 0.0


def tracking_latency_s(cfg: TrackingConfig, cycle_s: float) -> float:
    """The tracking chain's expected latency (s) from its [tracking] config and the PLC
    cycle: the frame's mean latency and hold (rig/optical.py: frame_delay_s) plus the
    filter's 1 / (2 pi f_c) when it is on. What a design check adds to the loop delay."""
    return frame_delay_s(cfg, cycle_s) + filter_delay_s(cfg)


def sensor_delay_s(s) -> float:
    """The surge's extra delay in the loop of scenario ``s``: tracking_latency_s when the
    tracker measures it through the thesis' filter, 0 with the encoder (read every cycle) and
    with the fused chain (tracking.chain = "fusion": FB_SurgeFusion applies each frame at its
    capture instant and leads the IMU by its latency, so its design delay is none; what it
    leaves, the cycle's rounding, tests/test_inwater_chain.py bounds at 2 ms)."""
    if not uses_tracking(s.tracking, in_water(s.rig)) or s.tracking.chain == "fusion":
        return 0.0
    return tracking_latency_s(s.tracking, s.cycle_s)


class TrackingInLoop:
    """The tracker on the floater body of a rig model, feeding ReadTracking's inputs."""

    def __init__(self, s, plc, model, data, body: str, package):
        self.tracker = OpticalTracker(s.tracking, s.cycle_s,
                                      np.random.default_rng([s.seed, TRACKER_STREAM]))
        self.plc, self.data = plc, data
        import mujoco

        self.body = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, body)
        self.sent = None
        # the PLC's switch to the tracker and its filter's settings are the package's
        # start-up ([[start_up]] when = "derived.tracking"), as an operator sets them
        self.image = process_image(None)
        self.on_frame = None  # f(frame) as each frame arrives, e.g. QTMServer.publish
        self.motion = MotionInLoop(s, plc, model, data, self.body) if has_program(
            plc, "ReadMotion") else None
        if s.tracking.chain == "fusion" and self.motion is None:
            from ..errors import ConfigError

            raise ConfigError(f'the fused chain needs a ReadMotion program in the PLC; the '
                              f'package {package.name} has none (rigs/hull has it)', None,
                              "tracking.chain")

    def cycle(self, t_s: float) -> float:
        """Capture if a frame is due, deliver what has arrived; returns the newest arrived
        frame's surge (m, NaN on a dropout or before the first frame)."""
        tr, d = self.tracker, self.data
        if tr.due(t_s):
            tr.capture(t_s, d.xpos[self.body], d.xmat[self.body])
        frame = tr.cycle(t_s)
        if frame is not self.sent:
            self.sent = frame
            self.image = process_image(frame)
            if self.on_frame is not None:
                self.on_frame(frame)
        self.plc.write_inputs(self.image)
        if self.motion is not None:
            self.motion.cycle(t_s, self.image)
        return self.image["qtm_x_mm"] * 1e-3


def has_program(plc, name: str) -> bool:
    try:
        plc.symbol(f"{name}.fSurge_m")
    except Exception:  # noqa: BLE001 - the compiled PLC names unknown symbols its own way
        return False
    return True


# the IMU's own stream, apart from the tracker's (TRACKER_STREAM)
IMU_STREAM = 22


class MotionInLoop:
    """The hull's motion chain (rigs/hull/plc/ReadMotion.st, issue 32) when the PLC has it:
    the IMU (rig/imu.py) on the floater body, sampled from MuJoCo's velocity of the body's
    origin (its change over a cycle), and the tracker's frame, written into ReadMotion's
    inputs every cycle; its settings (rig/fusion.py) at start-up."""

    QTM = {"qtm_frame": "nFrame", "qtm_x_mm": "fX_mm", "qtm_pitch_deg": "fPitch_deg",
           "qtm_residual_mm": "fResidual_mm"}
    IMU = {"imu_sample": "nImuSample", "imu_accel_x_m_per_s2": "fAccX",
           "imu_gyro_y_rad_per_s": "fGyroY"}

    def __init__(self, s, plc, model, data, body: int):
        from ..rig.fusion import FusionConfig, fusion_settings
        from ..rig.imu import Imu, ImuConfig

        imu_cfg = ImuConfig()
        self.imu = Imu(imu_cfg, s.cycle_s, np.random.default_rng([s.seed, IMU_STREAM]))
        self.plc, self.model, self.data, self.body = plc, model, data, body
        self.cycle_s = s.cycle_s
        for name, value in fusion_settings(FusionConfig(), s.tracking, imu_cfg,
                                           s.cycle_s).items():
            plc.write(name, value)
        # the package's switch: ReadMotion sets the flag ReadSurgePos sends the fused surge on by
        plc.write("ReadMotion.bSendFused", s.tracking.chain == "fusion")
        self.vel = np.zeros(6)
        self.prev = None
        self.syms = {k: plc.symbol(f"ReadMotion.{v}") for k, v in {**self.QTM,
                                                                   **self.IMU}.items()}

    def cycle(self, t_s: float, image: dict) -> None:
        import mujoco

        from ..rig.imu import process_image as imu_image

        mujoco.mj_objectVelocity(self.model, self.data, mujoco.mjtObj.mjOBJ_BODY, self.body,
                                 self.vel, 0)  # world frame: rotation, then translation
        lin = self.vel[3:].copy()
        accel = np.zeros(3) if self.prev is None else (lin - self.prev) / self.cycle_s
        self.prev = lin
        if self.imu.due(t_s):
            self.imu.sample(t_s, accel, self.data.xmat[self.body], float(self.vel[1]))
        im = imu_image(self.imu.cycle(t_s))
        for key, sym in self.syms.items():
            sym.set(image[key] if key in image else im[key])
