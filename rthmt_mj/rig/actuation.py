"""Two actuation concepts beside the thesis' position-through-springs mooring drive, model scale.

* ``force``: the mooring drive (AX5000 + AL3806, rthmt_mj/rig/drive.py) in torque mode. The PLC
  sends a force set point; the drive's current loop imposes it on the forcer, limited by the
  peak force and the I2t model as in position mode. The forcer is joined to the floater by a
  stiff load link with a load cell (instead of the 60.9 N/m spring); the ST closes a force loop
  on that load cell (rthmt_mj/rigs/concepts/common/FB_ForceLoop.st). This is the thesis' first wish
  for further work (ch. 10: force control instead of position control through a spring).
* ``cable``: an opposing pair of winches (motor + drum, drum radius, torque limit, each with its
  own velocity servo loop) paying out cables to the floater (rthmt_mj/rig/cable_model.py), a load cell
  in each cable, a pretension so that both stay taut, the ST's force loop commanding each
  winch's pay-out rate (admittance control), as SINTEF Ocean's ReaTHM cable-driven actuators
  (Sauder et al., OMAE 2016; Ueland, NTNU PhD 2021; "Performance of a Cable-Driven Robot Used
  for Cyber-Physical Testing of Floating Wind Turbines", J. Mar. Sci. Eng. 12, 1669, 2024).

The concept is the rig package's (rigs/force, rigs/cable: rig.toml ``actuation``); every
number is a scenario key (``actuation.*``); where no source gives it, it is an assumption
said beside it. The environmental drive and its spring stay the thesis' in all concepts: the
same floater, mooring and waves, only the mooring actuation differs.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from ..config import field, non_negative, positive
from .drive import BIT_ENABLE, BIT_ON, BIT_RUN, STATUS_FAULT, STATUS_FOLLOWING, STATUS_TORQUE

CONCEPTS = ("springs", "force", "cable")


@dataclass(frozen=True)
class ActuationConfig:
    # --- the ST force loop (FB_ForceLoop), both concepts -------------------------------------
    # force: out = set point + Kp e + Ki int(e), in N [calibrated on the twin's load tracking
    # test, 0.5/2/5 Hz, 2026-12-17: Kp 0.2 or Ki 60 make the forcer hunt (stick-slip on its
    # 5 N rail friction against the integral, and the 46 Hz link resonance); Kp 0, Ki 20 gave
    # the least phase at 2 Hz of (0, 5), (0, 10), (0, 20), (0.1, 10)]
    force_kp: float = field(0.0, check=non_negative, doc="[calibrated] force loop, N/N")
    # These are the dry rig's. On another floater the link's resonance may need less Ki: the
    # hull package's are a design choice by the rule of docs/explanation/actuation.md (rigs/hull/rig.toml
    # [defaults.actuation], studies/force_loop_tuning.py, rthmt_mj/design/force_loop.py).
    force_ki_per_s: float = field(20.0, check=non_negative, doc="[calibrated] force loop, 1/s")
    force_loop: bool = field(True, doc="false: set point straight to the actuator (open loop), "
                                       "for the qualification tests' comparison")
    # --- force: the load link and its load cell ------------------------------------------------
    # A 50 N S-beam load cell and its rod ends deflect ~0.2 mm at rated load [assumption]:
    # 2.5e5 N/m; its damping is structural, 2 % of critical against the 3 kg forcer [assumption].
    link_stiffness_n_per_m: float = field(2.5e5, check=positive, doc="[assumption]")
    link_damping_n_s_per_m: float = field(35.0, check=non_negative, doc="[assumption]")
    # The current loop of the AX5000 closes at 16 kHz; its bandwidth ~1 kHz [assumption, as in
    # rig/drive.py]: a first-order lag on the force set point.
    current_loop_bandwidth_hz: float = field(1000.0, check=positive, doc="[assumption]")
    # The force set point over EtherCAT as a DINT in mN [assumption: the AX5000's torque set
    # point S-0-0080 is 0.1 % of rated current (0.29 N here); the twin lets it be finer]
    force_bit_n: float = field(0.001, check=positive, doc="[assumption] set point N per bit")
    # --- load cells of the force and cable concepts (not the thesis' MX840 rings) ------------
    # An EtherCAT strain-gauge terminal (e.g. Beckhoff EL3356-0010, up to 10 kS/s) sampled
    # every PLC cycle behind a 200 Hz analog low-pass [assumption]
    loadcell_cutoff_hz: float = field(200.0, check=positive, doc="[assumption]")
    loadcell_sample_hz: float = field(1000.0, check=positive, doc="[assumption] one per cycle")
    # --- cable: winches, cables, pretension -------------------------------------------------
    # A small servo motor (Beckhoff AM8031-class: 1.4 N m standstill, 5.6 N m peak, rotor
    # 0.3e-4 kg m2) on a 25 mm radius drum of 2e-4 kg m2 [assumption]
    drum_radius_m: float = field(0.025, check=positive, doc="[assumption]")
    drum_inertia_kg_m2: float = field(2.0e-4, check=positive, doc="[assumption] drum")
    motor_inertia_kg_m2: float = field(0.3e-4, check=positive, doc="[assumption] rotor")
    winch_torque_limit_n_m: float = field(1.4, check=positive,
                                          doc="[assumption] continuous torque")
    # the winch drive's own velocity loop, P: bandwidth ~50 Hz on the drum's inertia [assumption]
    winch_velocity_gain_n_m_s: float = field(0.072, check=positive,
                                             doc="[assumption] N m per rad/s")
    # its integral time as the AX5000's velocity loop's [assumption, rig/drive.py: 10 ms]
    winch_velocity_ti_s: float = field(0.010, check=positive, doc="[assumption]")
    # Axial stiffness of each line: a Dyneema line with a soft in-line spring, as ReaTHM lines
    # carry to keep the winch's position error from becoming large force errors [assumption:
    # 2000 N/m]; damping 5 % of critical against the 15 kg floater [assumption].
    cable_stiffness_n_per_m: float = field(2000.0, check=positive, doc="[assumption]")
    cable_damping_n_s_per_m: float = field(17.0, check=non_negative, doc="[assumption]")
    # Both lines pretensioned so that neither goes slack: T = pretension +- net/2 [assumption:
    # 30 N, above half the largest net force the pair applies on the dry rig, ~2 x 20 N]
    pretension_n: float = field(30.0, check=positive, doc="[assumption]")
    min_tension_n: float = field(5.0, check=non_negative,
                                 doc="[assumption] the least set point a line is given")
    # pay-out rate fed forward from the floater's velocity (the encoder's, in the PLC)
    velocity_feedforward: bool = field(True, doc="cable: floater velocity fed forward")
    # admittance of the cable force loop: pay-out rate per N of tension error [assumption:
    # 1/(k_cable * 10 ms), a 10 ms tension time constant on the cable's stiffness]
    cable_admittance_m_per_s_per_n: float = field(0.05, check=positive, doc="[assumption]")


class ForceDrive:
    """The AX5000 in torque mode: control word as in position mode, force set point (DINT),
    current loop as a first-order lag, peak force lowered to the continuous rating by I2t."""

    __slots__ = ("cfg", "bit_n", "alpha", "force_n", "theta", "force_limit_n", "torque_on",
                 "following", "status_word", "fault")

    def __init__(self, drive_cfg, act: ActuationConfig, cycle_s: float):
        self.cfg = drive_cfg
        self.bit_n = act.force_bit_n
        self.alpha = 1.0 - math.exp(-2.0 * math.pi * act.current_loop_bandwidth_hz * cycle_s)
        self.force_n = 0.0
        self.theta = 0.0
        self.force_limit_n = drive_cfg.peak_force_n
        self.torque_on = self.following = self.fault = False
        self.status_word = 0

    def cycle(self, ctrl_word: int, force_counts: int, dt_s: float) -> float:
        """The force the forcer puts on its wagon over the coming cycle (N)."""
        cfg = self.cfg
        ratio = self.force_n / cfg.continuous_force_n
        self.theta += (ratio * ratio - self.theta) * (dt_s / cfg.thermal_time_constant_s)
        self.force_limit_n = cfg.continuous_force_n if self.theta >= 1.0 else cfg.peak_force_n
        powered = bool(ctrl_word & BIT_ON) and bool(ctrl_word & BIT_ENABLE)
        run = powered and bool(ctrl_word & BIT_RUN)
        target = force_counts * self.bit_n if run else 0.0
        if not powered:
            self.force_n = 0.0
        else:
            self.force_n += self.alpha * (target - self.force_n)
        limit = self.force_limit_n
        self.force_n = max(-limit, min(limit, self.force_n))
        self.torque_on, self.following = powered, run
        self.status_word = ((STATUS_TORQUE if powered else 0) | (STATUS_FOLLOWING if run else 0)
                            | (STATUS_FAULT if self.fault else 0))
        return self.force_n


class WinchDrive:
    """A winch's servo drive in velocity mode: the drum's rate set point (DINT, rad/s per bit)
    tracked by its own proportional velocity loop inside MuJoCo (implicit), torque limited."""

    __slots__ = ("gain", "ki", "limit", "bit", "rate_cmd", "integral_n_m", "torque_on",
                 "following", "status_word")

    RATE_BIT_RAD_PER_S = 1e-6  # the rate set point's LSB [assumption]
    BRAKE_FACTOR = 10.0

    def __init__(self, act: ActuationConfig):
        self.gain = act.winch_velocity_gain_n_m_s
        self.ki = self.gain / act.winch_velocity_ti_s
        self.integral_n_m = 0.0
        self.limit = act.winch_torque_limit_n_m
        self.bit = self.RATE_BIT_RAD_PER_S
        self.rate_cmd = 0.0
        self.torque_on = self.following = False
        self.status_word = 0

    def cycle(self, ctrl_word: int, rate_counts: int, rate_rad_per_s: float, torque_n_m: float,
              dt_s: float) -> tuple[float, float, float]:
        """(velocity gain, rate set point, integral torque) for the drum's actuator over the
        coming cycle; the velocity loop's integral frozen while the torque saturates."""
        powered = bool(ctrl_word & BIT_ON) and bool(ctrl_word & BIT_ENABLE)
        run = powered and bool(ctrl_word & BIT_RUN)
        self.rate_cmd = rate_counts * self.bit if run else 0.0
        if not powered:
            self.integral_n_m = 0.0
        elif abs(torque_n_m) < self.limit:
            self.integral_n_m += self.ki * (self.rate_cmd - rate_rad_per_s) * dt_s
            self.integral_n_m = max(-self.limit, min(self.limit, self.integral_n_m))
        self.torque_on, self.following = powered, run
        self.status_word = (STATUS_TORQUE if powered else 0) | (STATUS_FOLLOWING if run else 0)
        # unpowered, the winch's holding brake holds the drum [assumption: a spring-applied
        # brake, modelled as a stiff velocity hold at the same torque limit]
        gain = self.gain if powered else self.BRAKE_FACTOR * self.gain
        return gain, self.rate_cmd, self.integral_n_m
