"""An inertial measurement unit (IMU) on the floater: the accelerometer along the body's x
axis and the gyroscope about its y axis, as a basin bolts one to a model beside the optical
tracker's markers (issue 32: the motion chain a basin uses), model scale, SI units.

The model, per sample n (instant t_n = n / rate_hz):
* specific force along body x, f_x = (a - g) . e_x, with a the body origin's acceleration in
  the world frame, g = (0, 0, -9.81) m/s2 and e_x the body's x axis (R[:, 0]); on a hull
  pitched by theta (bow down positive, MuJoCo's hinge about +y) f_x = a_x cos(theta) -
  (a_z + g) sin(theta): the pitch puts g sin(theta) into the surge channel, which a fusion
  has to take out;
* pitch rate about body y;
* each channel: a constant bias (the turn-on residual after calibration), white noise of
  the given density (sigma = density sqrt(rate / 2), the band up to Nyquist), and a latency
  (the sample is delivered ``latency_s`` after t_n, rounded up to the next PLC cycle; the
  process image holds the newest).
Every number below is an assumption of a typical MEMS unit, named beside it; a lab puts its
datasheet's in.
"""
from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass

import numpy as np

from ..config import field, non_negative, positive

G_M_PER_S2 = 9.81


@dataclass(frozen=True)
class ImuConfig:
    rate_hz: float = field(400.0, check=positive,
                           doc="[assumption] output rate of a MEMS IMU on EtherCAT")
    latency_s: float = field(0.002, check=non_negative,
                             doc="[assumption] internal filter + bus, sample to the PLC")
    accel_noise_density: float = field(6e-4, check=non_negative,
                                       doc="[assumption] m/s2/sqrt(Hz), ~60 ug/sqrt(Hz)")
    accel_bias_m_per_s2: float = field(5e-3, doc="[assumption] 0.5 mg turn-on residual")
    gyro_noise_density: float = field(1.7e-4, check=non_negative,
                                      doc="[assumption] rad/s/sqrt(Hz), ~0.01 deg/s/sqrt(Hz)")
    gyro_bias_rad_per_s: float = field(1e-4, doc="[assumption] ~20 deg/h turn-on residual")


@dataclass
class ImuSample:
    number: int
    accel_x_m_per_s2: float
    gyro_y_rad_per_s: float
    arrival_s: float


def specific_force_x(accel_world: np.ndarray, rotation: np.ndarray) -> float:
    """(a - g) . e_x: the accelerometer's x reading of a body with rotation matrix
    ``rotation`` (body to world, 3 x 3) accelerating at ``accel_world`` (m/s2)."""
    r = np.asarray(rotation, float).reshape(3, 3)
    a = np.asarray(accel_world, float) - np.array([0.0, 0.0, -G_M_PER_S2])
    return float(a @ r[:, 0])


class Imu:
    """``due(t)``: a sample is due at this PLC cycle; ``sample(t, accel, rotation, rate_y)``
    takes the true motion then; ``cycle(t)`` returns the newest sample that has arrived."""

    def __init__(self, cfg: ImuConfig, cycle_s: float, rng: np.random.Generator):
        self.cfg, self.cycle_s, self.rng = cfg, cycle_s, rng
        self.period_s = 1.0 / cfg.rate_hz
        nyquist_band = 0.5 * cfg.rate_hz
        self.sigma_accel = cfg.accel_noise_density * math.sqrt(nyquist_band)
        self.sigma_gyro = cfg.gyro_noise_density * math.sqrt(nyquist_band)
        self.number = 0
        self.next_s = 0.0
        self.in_flight: deque[ImuSample] = deque()
        self.latest: ImuSample | None = None

    def due(self, t_s: float) -> bool:
        return t_s + 1e-9 >= self.next_s

    def sample(self, t_s: float, accel_world, rotation, rate_y_rad_per_s: float) -> ImuSample:
        c = self.cfg
        self.number += 1
        self.next_s = self.number * self.period_s
        fx = (specific_force_x(accel_world, rotation) + c.accel_bias_m_per_s2
              + self.rng.normal(0.0, self.sigma_accel))
        wy = rate_y_rad_per_s + c.gyro_bias_rad_per_s + self.rng.normal(0.0, self.sigma_gyro)
        arrival = math.ceil((t_s + c.latency_s) / self.cycle_s - 1e-9) * self.cycle_s
        s = ImuSample(self.number, float(fx), float(wy), arrival)
        self.in_flight.append(s)
        return s

    def cycle(self, t_s: float) -> ImuSample | None:
        q = self.in_flight
        while q and q[0].arrival_s <= t_s + 1e-9:
            self.latest = q.popleft()
        return self.latest


def process_image(sample: ImuSample | None) -> dict:
    """The sample as the PLC's inputs (ReadMotion's %I*: nImuSample, fAccX, fGyroY)."""
    if sample is None:
        return {"imu_sample": 0, "imu_accel_x_m_per_s2": 0.0, "imu_gyro_y_rad_per_s": 0.0}
    return {"imu_sample": sample.number, "imu_accel_x_m_per_s2": sample.accel_x_m_per_s2,
            "imu_gyro_y_rad_per_s": sample.gyro_y_rad_per_s}
