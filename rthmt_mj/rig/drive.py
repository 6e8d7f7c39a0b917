"""AX5000 drive with an AL3806 linear motor: control word, cascade, limits, status word.

The cascade is position P (Kv) -> velocity PI (Kp, Ti) -> current loop. The current loop of
the AX5000 closes at 16 kHz (bandwidth above 1 kHz), far above the 0.5 ms physics step; it is
modelled by what it imposes on the rig: the force constant, the peak current (1400 N) and the
motor's I2t thermal limit (287 N continuous). The velocity loop's proportional part and the
position loop act inside MuJoCo (see rthmt_mj/rigs/dry/model/rig.xml) so that they integrate implicitly.

Control word bits [C.2-C.4]: 15 drive on, 14 enable, 13 reset/halt (1 = run, 0 = halt).
Status word bits: 3 = drive follows the target position [C.3]; 1 = torque on, 12 = fault
latched [assumption: the thesis names only bit 3].
"""
from __future__ import annotations

import math

from .params import DriveConfig

BIT_RUN = 1 << 13
BIT_ENABLE = 1 << 14
BIT_ON = 1 << 15
STATUS_TORQUE = 1 << 1
STATUS_FOLLOWING = 1 << 3
STATUS_FAULT = 1 << 12


class Drive:
    """One drive's controller state. ``begin_cycle`` once per 1 ms PLC cycle; ``substep``
    before each physics step gives the actuator parameters for that step."""

    __slots__ = ("cfg", "kv", "vlim", "K", "C", "ki", "target_m", "ref_m", "hold_m",
                 "integral_n", "theta", "force_limit_n", "fault", "fault_cause", "torque_on",
                 "following", "end_switch_m", "_ref_start", "_ref_end", "status_word")

    def __init__(self, cfg: DriveConfig, end_switch_m: float):
        self.cfg = cfg
        self.kv, self.vlim = cfg.resolved()
        self.C = cfg.force_constant_n_per_a * cfg.velocity_kp_a_per_m_per_s
        self.K = self.C * self.kv
        self.ki = self.C / cfg.velocity_ti_s
        self.end_switch_m = end_switch_m
        self.target_m = 0.0
        self.ref_m = 0.0
        self.hold_m = 0.0
        self.integral_n = 0.0
        self.theta = 0.0
        self.force_limit_n = cfg.peak_force_n
        self.fault = False
        self.fault_cause = ""
        self.torque_on = False
        self.following = False
        self._ref_start = 0.0
        self._ref_end = 0.0
        self.status_word = 0

    def begin_cycle(self, ctrl_word: int, target_counts: int, x_m: float, v_m_per_s: float,
                    force_n: float, dt_s: float) -> None:
        """Read the control word and target (DINT counts), update limits and the set point
        interpolation over the coming cycle."""
        cfg = self.cfg
        # I2t: theta = 1 when the RMS force has reached the continuous rating.
        ratio = force_n / cfg.continuous_force_n
        self.theta += (ratio * ratio - self.theta) * (dt_s / cfg.thermal_time_constant_s)
        self.force_limit_n = cfg.continuous_force_n if self.theta >= 1.0 else cfg.peak_force_n

        if abs(x_m) >= self.end_switch_m and self.torque_on:
            self.fault = True
            self.fault_cause = "magnetic end switch"
        if ctrl_word & (BIT_ON | BIT_ENABLE) == 0:
            self.fault = False  # power off clears a latched fault [assumption]
            self.fault_cause = ""
        powered = bool(ctrl_word & BIT_ON) and bool(ctrl_word & BIT_ENABLE) and not self.fault
        run = powered and bool(ctrl_word & BIT_RUN)
        if not powered:
            self.ref_m = x_m
            self.hold_m = x_m
            self.integral_n = 0.0
        else:
            if not self.torque_on:  # switch-on: start from where the wagon stands
                self.ref_m = x_m
                self.hold_m = x_m
            if run:
                self.target_m = target_counts * cfg.position_bit_m
            else:
                if self.following:  # halt: stop where the set point is now
                    self.hold_m = self.ref_m
                self.target_m = self.hold_m
        self.torque_on = powered
        self.following = run
        # Velocity-limited set point, interpolated linearly over the cycle as the AX5000
        # fine-interpolates cyclic set points.
        step = self.vlim * dt_s
        delta = self.target_m - self.ref_m
        if delta > step:
            delta = step
        elif delta < -step:
            delta = -step
        self._ref_start = self.ref_m
        self._ref_end = self.ref_m + delta
        self.ref_m = self._ref_end
        if powered:
            # Velocity-loop integral (anti-windup: frozen while the force saturates).
            error_v = self.kv * (self._ref_end - x_m) - v_m_per_s
            if abs(force_n) < self.force_limit_n:
                self.integral_n += self.ki * error_v * dt_s
                limit = self.force_limit_n
                self.integral_n = max(-limit, min(limit, self.integral_n))
        self.status_word = ((STATUS_TORQUE if powered else 0)
                            | (STATUS_FOLLOWING if run else 0)
                            | (STATUS_FAULT if self.fault else 0))

    def actuator(self, dt_s: float) -> tuple[float, float, float, float]:
        """(reference at cycle start, reference rate, K, C) for the actuator over the cycle."""
        if not self.torque_on:
            return 0.0, 0.0, 0.0, 0.0
        start = self._ref_start + self.integral_n / self.K
        return start, (self._ref_end - self._ref_start) / dt_s, self.K, self.C


def wrap_dint(value: int) -> int:
    return ((value + 0x8000_0000) & 0xFFFF_FFFF) - 0x8000_0000


def position_counts(x_m: float, bit_m: float) -> int:
    """Drive position as a wrapping DINT of ``bit_m`` per bit (actual positions: 0.5e-7 m)."""
    return wrap_dint(int(math.floor(x_m / bit_m + 0.5)))
