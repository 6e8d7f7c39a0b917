"""Optical 6-DOF tracking of the floater, as the basin measures a floating model (QTM).

In the ocean basin there is no rail and no encoder: Qualisys Track Manager (QTM) computes the
model's 6-DOF pose from camera images of its markers and sends it on, at 25 Hz in the thesis'
EMT, over EtherCAT to TwinCAT, where a filter took out noise and the occasional large
residual before RIFLEX saw it [thesis 3.5]; QTM can run at 400 Hz [ch. 10].

The model, per frame n (capture instant t_n = n / frame_rate_hz, counted from the first cycle):
* the pose is the body's pose at t_n (the middle of the exposure) relative to its rest pose
  (the QTM origin is calibrated at the floater's rest: [assumption]);
* Gaussian noise on each position axis (``noise_mm``) and each angle (``noise_deg``);
* occlusion: dropouts start as a Poisson process of rate ``dropout_rate_per_s`` in time and
  last an exponentially distributed ``dropout_mean_s``, whatever the frame rate (the markers
  are hidden, not the frames: the same seed hides the same stretches at 25 and 400 Hz); a
  frame captured inside one still comes (its counter counts) but the body is not tracked:
  NaN pose and residual, as QTM streams a body it lost;
* outliers: with rate ``outlier_rate_per_s`` a frame's position is off by ``outlier_mm``
  (Gaussian per axis) and its residual reads ``outlier_residual_fraction`` of that offset;
* the frame arrives exposure / 2 + processing + network + U(0, jitter) after t_n, rounded up
  to the next PLC cycle; the process image holds the newest arrived frame.
Positions in mm, angles in degrees, as QTM delivers them; model scale.
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np

from ..config import field, non_negative, one_of, positive


def _frame_rate(value: float) -> str | None:
    return None if 1.0 <= value <= 1000.0 else "must be within 1 to 1000 Hz"


@dataclass(frozen=True)
class TrackingConfig:
    """The surge sensor of the floater and the PLC filter behind it (FB_PoseFilter)."""
    sensor: str = field("auto", check=one_of("auto", "encoder", "tracking"),
                        doc="surge to the PLC from the carriage encoder or the optical "
                            "tracker; auto: tracking for a hull in water, encoder on the rail")
    # what the PLC sends the FEM of the tracker's surge: the thesis' filter (ReadTracking /
    # FB_PoseFilter, rigs/dry), or the frames fused with an IMU on the hull (ReadMotion /
    # FB_SurgeFusion, a package's own chain: rigs/hull; issue 32, docs/explanation/in-water.md)
    chain: str = field("filter", check=one_of("filter", "fusion"),
                       doc="filter: FB_PoseFilter's surge [3.5]; fusion: the package's "
                           "ReadMotion (tracker + IMU, rigs/hull)")
    frame_rate_hz: float = field(25.0, check=_frame_rate,
                                 doc="[3.5] 25 Hz in the EMT; up to 400 Hz possible [ch. 10]")
    exposure_s: float = field(0.001, check=non_negative,
                              doc="[assumption] 1 ms marker exposure; half of it counts as delay")
    processing_s: float = field(0.004, check=non_negative,
                                doc="[assumption] QTM's real-time 3D/6D solve, a few ms")
    network_s: float = field(0.001, check=non_negative,
                             doc="[assumption] QTM PC to the PLC (EtherCAT [3.5, ch. 10])")
    jitter_s: float = field(0.001, check=non_negative, doc="[assumption] uniform 0..jitter")
    noise_mm: float = field(0.1, check=non_negative,
                            doc="[assumption] 1-sigma position noise per axis of a basin "
                                "calibration")
    noise_deg: float = field(0.02, check=non_negative, doc="[assumption] 1-sigma per angle")
    dropout_rate_per_s: float = field(0.1, check=non_negative,
                                      doc="[assumption] occlusions (spray, crests) per second")
    dropout_mean_s: float = field(0.08, check=positive,
                                  doc="[assumption] mean occlusion, 2 frames at 25 Hz")
    outlier_rate_per_s: float = field(0.1, check=non_negative,
                                      doc="[assumption] 'occasional large residuals' [3.5]")
    outlier_mm: float = field(30.0, check=non_negative,
                              doc="[assumption] 1-sigma offset per axis of a bad solve")
    outlier_residual_fraction: float = field(0.2, check=non_negative,
                                             doc="[assumption] residual (mm) per mm of offset")
    residual_mm: float = field(0.3, check=non_negative,
                               doc="[assumption] residual of a good frame")
    # FB_PoseFilter (rthmt_mj/rigs/dry/plc/FB_PoseFilter.st), written into the PLC at start-up
    filter: bool = field(True, doc="outlier gate and low-pass on (off: raw frames, held)")
    filter_cutoff_hz: float = field(5.0, check=positive,
                                    doc="[assumption] first-order low-pass, above the wave "
                                        "band (Tp 12 s at lambda 60: 0.65 Hz)")
    filter_max_residual_mm: float = field(2.0, check=positive,
                                          doc="[assumption] frames above it are rejected")
    filter_gate_m: float = field(0.01, check=positive,
                                 doc="[assumption] jump allowed beyond max speed x elapsed")
    filter_max_speed_m_per_s: float = field(1.0, check=positive,
                                            doc="[assumption] above the hull's surge speed")
    hold_frames: float = field(1.5, check=positive,
                               doc="frames without a good one before the hold flag [assumption]")
    trip_after_s: float = field(0.5, check=positive,
                                doc="[assumption] hold longer than this trips (cause 9)")


def uses_tracking(cfg: TrackingConfig, in_water: bool) -> bool:
    """The floater's surge sensor: the encoder on the rail, the tracker in water (``in_water``:
    the rig package's)."""
    if cfg.sensor == "auto":
        return in_water
    return cfg.sensor == "tracking"


@dataclass
class Frame:
    """One QTM frame: counter from 1, capture time (us), pose (mm, deg), residual (mm)."""
    number: int
    timestamp_us: int
    position_mm: tuple
    euler_deg: tuple  # roll, pitch, yaw about the body's x, y, z (QTM's default order)
    rotation: tuple  # 3 x 3 rotation matrix, column-major as QTM streams it
    residual_mm: float
    arrival_s: float
    tracked: bool = True
    outlier: bool = False


NAN3 = (math.nan,) * 3


def euler_from_matrix(r: np.ndarray) -> tuple:
    """Roll, pitch, yaw (deg) of a rotation matrix, R = Rx(roll) Ry(pitch) Rz(yaw), QTM's
    default rotation order."""
    pitch = math.asin(max(-1.0, min(1.0, r[0, 2])))
    roll = math.atan2(-r[1, 2], r[2, 2])
    yaw = math.atan2(-r[0, 1], r[0, 0])
    return tuple(math.degrees(a) for a in (roll, pitch, yaw))


def matrix_from_euler(euler_deg) -> np.ndarray:
    a, b, c = (math.radians(v) for v in euler_deg)
    rx = np.array([[1, 0, 0], [0, math.cos(a), -math.sin(a)], [0, math.sin(a), math.cos(a)]])
    ry = np.array([[math.cos(b), 0, math.sin(b)], [0, 1, 0], [-math.sin(b), 0, math.cos(b)]])
    rz = np.array([[math.cos(c), -math.sin(c), 0], [math.sin(c), math.cos(c), 0], [0, 0, 1]])
    return rx @ ry @ rz


def frame_delay_s(cfg: TrackingConfig, cycle_s: float) -> float:
    """Mean delay (s) from the pose to the PLC's input: half the exposure, processing,
    network, half the jitter, half a PLC cycle (arrival rounded up to a cycle) and half a frame
    (the process image holds a frame until the next arrives)."""
    return (0.5 * cfg.exposure_s + cfg.processing_s + cfg.network_s + 0.5 * cfg.jitter_s
            + 0.5 * cycle_s + 0.5 / cfg.frame_rate_hz)


class OpticalTracker:
    """Frames of one body; ``due(t_s)`` says a capture is due at this PLC cycle, ``capture``
    takes the true pose (position m, rotation matrix) then, ``cycle(t_s)`` returns the newest
    frame that has arrived (None before the first)."""

    def __init__(self, cfg: TrackingConfig, cycle_s: float, rng: np.random.Generator):
        self.cfg, self.cycle_s, self.rng = cfg, cycle_s, rng
        self.period_s = 1.0 / cfg.frame_rate_hz
        self.delay_s = 0.5 * cfg.exposure_s + cfg.processing_s + cfg.network_s
        self.next_capture_s = 0.0
        self.number = 0
        # occlusions from their own stream, so that they do not depend on the frame rate
        self._occlusion_rng = np.random.default_rng(int(rng.integers(2 ** 62)))
        self.dropout_from_s, self.dropout_until_s = -math.inf, -math.inf
        self._next_dropout()
        self.in_flight: deque[Frame] = deque()
        self.latest: Frame | None = None
        self.origin_m = None
        self.frames: list[Frame] = []  # every frame made, for tests and the QTM stream
        self.keep_frames = False

    def mean_delay_s(self) -> float:
        """Capture to the PLC: the frame's latency plus half a frame of hold, mean."""
        return frame_delay_s(self.cfg, self.cycle_s)

    def _next_dropout(self) -> None:
        c, r = self.cfg, self._occlusion_rng
        if c.dropout_rate_per_s <= 0:
            self.dropout_from_s = self.dropout_until_s = math.inf
            return
        start = max(self.dropout_until_s, 0.0) + r.exponential(1.0 / c.dropout_rate_per_s)
        self.dropout_from_s, self.dropout_until_s = start, start + r.exponential(c.dropout_mean_s)

    def occluded(self, t_s: float) -> bool:
        while t_s >= self.dropout_until_s:
            self._next_dropout()
        return t_s >= self.dropout_from_s

    def due(self, t_s: float) -> bool:
        return t_s + 1e-9 >= self.next_capture_s

    def capture(self, t_s: float, position_m, rotation) -> Frame:
        c, rng = self.cfg, self.rng
        pos = np.asarray(position_m, dtype=float)
        rot = np.asarray(rotation, dtype=float).reshape(3, 3)
        if self.origin_m is None:
            self.origin_m = (pos.copy(), rot.copy())
        p0, r0 = self.origin_m
        self.number += 1
        self.next_capture_s = self.number * self.period_s
        dt = self.period_s
        jitter = rng.uniform(0.0, c.jitter_s) if c.jitter_s else 0.0
        arrival = t_s + self.delay_s + jitter
        arrival = math.ceil(arrival / self.cycle_s - 1e-9) * self.cycle_s
        stamp = int(round(t_s * 1e6))
        if self.occluded(t_s):
            frame = Frame(self.number, stamp, NAN3, NAN3, (math.nan,) * 9, math.nan, arrival,
                          tracked=False)
        else:
            rel = r0.T @ rot
            xyz = (pos - p0) * 1e3 + rng.normal(0.0, c.noise_mm, 3)
            euler = np.array(euler_from_matrix(rel)) + rng.normal(0.0, c.noise_deg, 3)
            residual = c.residual_mm * (1.0 + 0.2 * abs(rng.normal()))
            outlier = rng.random() < c.outlier_rate_per_s * dt
            if outlier:
                off = rng.normal(0.0, c.outlier_mm, 3)
                xyz = xyz + off
                residual += c.outlier_residual_fraction * float(np.linalg.norm(off))
            r = matrix_from_euler(euler)
            frame = Frame(self.number, stamp, tuple(float(v) for v in xyz),
                          tuple(float(v) for v in euler), tuple(float(v) for v in r.T.ravel()),
                          float(residual), arrival, outlier=outlier)
        self.in_flight.append(frame)
        if self.keep_frames:
            self.frames.append(frame)
        return frame

    def cycle(self, t_s: float) -> Frame | None:
        q = self.in_flight
        while q and q[0].arrival_s <= t_s + 1e-9:
            self.latest = q.popleft()
        return self.latest


def process_image(frame: Frame | None) -> dict:
    """The frame as the PLC's inputs (rig_io.toml [inputs]: ReadTracking.*)."""
    if frame is None:
        return {"qtm_frame": 0, "qtm_x_mm": math.nan, "qtm_y_mm": math.nan,
                "qtm_z_mm": math.nan, "qtm_roll_deg": math.nan, "qtm_pitch_deg": math.nan,
                "qtm_yaw_deg": math.nan, "qtm_residual_mm": math.nan}
    x, y, z = frame.position_mm
    roll, pitch, yaw = frame.euler_deg
    return {"qtm_frame": frame.number, "qtm_x_mm": x, "qtm_y_mm": y, "qtm_z_mm": z,
            "qtm_roll_deg": roll, "qtm_pitch_deg": pitch, "qtm_yaw_deg": yaw,
            "qtm_residual_mm": frame.residual_mm}
