"""Parameters of the dry rig and its drives, model scale, SI units.

Each default cites the thesis (Moen 2014, section in brackets; docs/reference/rig-facts.md) or is an
assumption explained beside it; every one is a scenario key (``rig.*``, ``drive.*``).
"""
from __future__ import annotations

from dataclasses import dataclass

from ..config import field, non_negative, one_of, positive


def _optional_positive(value) -> str | None:
    return None if value is None or value > 0 else "must be > 0"


def _optional_non_negative(value) -> str | None:
    return None if value is None or value >= 0 else "must be >= 0"


@dataclass(frozen=True)
class DriveKeys:
    """One drive's own values in a scenario, by the drive's name in its package
    (``[rig.drives.NAME]``; issue 37): over the package's [[drives]] values, which are over
    the rig.spring_* defaults. Unset: the package's."""
    spring_stiffness_n_per_m: float | None = field(None, check=_optional_positive,
                                                   doc="this drive's spring [choice]")
    spring_preelongation_m: float | None = field(None, check=_optional_non_negative,
                                                 doc="this drive's spring at home [choice]")
    software_limit_m: float | None = field(None, check=_optional_positive,
                                           doc="this drive's software limit [choice]")


@dataclass(frozen=True)
class CoupledKeys:
    """One coupled DOF's own values in a scenario, by its name (surge, sway, heave:
    ``[rig.coupled.NAME]``; issue 37): over the package's [[coupled]] values, which are over
    rig.surge_limit_m (rthmt_mj/rig/limits.py). Unset: the package's."""
    stroke_limit_m: float | None = field(None, check=_optional_positive,
                                         doc="the floater's stroke limit on this axis [choice]")


@dataclass(frozen=True)
class RigConfig:
    # The rig package (rigs/NAME/rig.toml, rthmt_mj/rig/package.py): its MJCF, PLC, I/O map,
    # coupled DOFs and link symbols. A path against the scenario file's folder, or a shipped
    # name (dry, hull, 2dof); '' takes the shipped package of rig.model. Made absolute when
    # the scenario is loaded.
    package: str = field("", doc="rigs/NAME: the rig package ('' from rig.model)")
    # The old way to name the rig (before packages): "rig.xml" is the dry rig's package,
    # "hull_in_water.xml" the hull's. With rig.package set it is the package's MJCF file
    # name (set when the scenario is loaded; given, it must agree). The in-water scenarios
    # set the hull's mass, carriage_mass_kg, and zero friction.
    model: str = field("", doc="old: a shipped package's MJCF file name (use rig.package)")
    # The mooring actuation put onto the package (issue 18, rthmt_mj/rig/concept_package.py):
    # "force" (the mooring drive in torque mode on a load link) or "cable" (an opposing winch
    # pair), on any 1-DOF package with the thesis' PLC (rigs/dry, rigs/hull); '' the
    # package's own (rigs/force and rigs/cable are rigs/dry with it put on)
    actuation: str = field("", check=one_of("", "springs", "force", "cable"),
                           doc="'' the package's own mooring actuation, or force, cable")
    # each drive's own values by its name (DriveKeys): --set rig.drives.NAME.KEY=VALUE
    drives: dict[str, DriveKeys] = field({}, doc="per drive by name: its spring, its limit")
    # each coupled DOF's own values by its name (CoupledKeys): --set rig.coupled.sway.KEY=VALUE
    coupled: dict[str, CoupledKeys] = field({}, doc="per coupled DOF by name: its stroke limit")
    carriage_mass_kg: float = field(15.0, check=positive, doc="[8.1.2] the most it could carry; "
                                    "the floater's mass (the hull's: 406 kg, table 5.1)")
    spring_stiffness_n_per_m: float = field(60.9, check=positive, doc="both springs [6]")
    # Both springs are alike [6]; at home (drives at zero, carriage at the springs' equilibrium)
    # each is stretched by the mean of the PLC's springOffset1 = 0.312 m and springOffset2 =
    # 0.355 m [C.6] [derived]. Their difference is what one start-up left: the carriage stood
    # 2.15 cm off equilibrium, inside the 2.3 cm that static friction holds, and the PLC
    # calibrates its offsets against the force rings at each start (appendix E).
    # 0 (a spring at its natural length at home) is a lab's choice too; at or beyond the home
    # length the natural length would be zero or negative (rthmt_mj/scenario/checks.py)
    spring_preelongation_m: float = field(0.3335, check=non_negative, doc="[derived from C.6]")
    # The 0.17-0.70 m linear range [6] is read as the spring's length between its hooks; the
    # home length sits in its middle so the 0.25 m decay release [8.1] stays inside it.
    spring_length_home_m: float = field(0.435, check=positive, doc="[assumption]")
    spring_linear_min_m: float = field(0.17, check=positive, doc="[6]")
    spring_linear_max_m: float = field(0.70, check=positive, doc="[6]")
    springs_attached: bool = field(True, doc="false for the friction tests: carriage alone")
    friction_static_n: float = field(2.81, check=non_negative, doc="[table 8.1] at 15 kg")
    friction_kinetic_n: float = field(3.40, check=non_negative, doc="[table 8.1] at 0.15 m/s")
    # Below this speed the carriage counts as stuck and the static limit applies [assumption:
    # 1 mm/s, well under the 0.15 m/s tow speed and the decay's 0.7 m/s peak].
    stick_velocity_m_per_s: float = field(0.001, check=positive, doc="[assumption]")
    # Sliding friction law: "coulomb" (F_k at any speed, today's) or "stribeck" (issue 17):
    # F(v) = F_c + (F_peak - F_c) exp(-(v / v_s)^2) + c_v |v|, F_c chosen so that F(0.15 m/s)
    # = friction_kinetic_n, the speed table 8.1 measured it at. F_peak defaults to the stick
    # model's breakaway (friction_static_n), so sliding starts where sticking ends; v_s and
    # c_v are [assumption] (a hump decaying by 1 cm/s, a grease viscosity of 4 N s/m: 0.6 N
    # of the 3.40 N at 0.15 m/s); the thesis measured one speed only.
    friction_law: str = field("coulomb", check=one_of("coulomb", "stribeck"),
                              doc="coulomb | stribeck (velocity-dependent) [issue 17]")
    stribeck_peak_n: float = field(0.0, check=non_negative,
                                   doc="F at v -> 0+; 0: friction_static_n (the breakaway)")
    stribeck_velocity_m_per_s: float = field(0.01, check=positive, doc="[assumption] v_s")
    viscous_friction_n_s_per_m: float = field(4.0, check=non_negative, doc="[assumption] c_v")
    # Elastic displacement before sliding of a preloaded rolling bearing [assumption: 10 um,
    # typical of linear guides, Dupont et al. 2002]; sets the stick anchor's stiffness.
    presliding_displacement_m: float = field(1e-5, check=positive, doc="[assumption]")
    # Friction is not scaled with the carriage mass: the thesis found the decay unchanged
    # when mass was added [8.1.2]; bearing preload dominates.
    drive_wagon_mass_kg: float = field(3.0, check=positive, doc="[assumption] AL3806 forcer+plate")
    drive_wagon_friction_n: float = field(5.0, check=non_negative, doc="[assumption]")
    # Encoders are zeroed wherever the carriage stands at start-up; friction leaves it
    # 1-2 cm apart from start to start [5.2.13]: uniform in +-half of this.
    start_position_scatter_m: float = field(0.02, check=non_negative, doc="[5.2.13] peak to peak")
    physics_step_s: float = field(0.0005, check=positive, doc="[6.2.6] half the PLC cycle")
    # Magnetic end switches cut torque when a drive wagon passes them [6.4]; the software
    # limits (+-0.4 m left, +-0.35 m right [C.2, C.4]) sit inside them [assumption: 0.42 m].
    end_switch_m: float = field(0.42, check=positive, doc="[6.4] [assumption: position]")
    # The PLC's trip on the carriage's surge (DriveCommandsLeft.SurgeLimit) [5.2.3 +-0.4 m]:
    # every coupled DOF's stroke limit where neither its package's [[coupled]] stroke_limit_m
    # nor the scenario's rig.coupled.NAME.stroke_limit_m says otherwise (rig/limits.py).
    surge_limit_m: float = field(0.4, check=positive, doc="[5.2.3] PLC trip on the surge")


# Drive tunings. Kv and the velocity limit are the two numbers the thesis does not give; they
# are chosen so that the measurements of 8.0.1 and 8.1.1 come out when measured the same way
# (tests/test_drive.py), see models/README.md.
TUNINGS = {
    # 2 s sine lags ~3 ms [8.0.1]; 6 cm step reaches 90 % in ~31 ms [8.0.1]
    "default": {"kv_per_s": 250.0, "velocity_limit_m_per_s": 2.0},
    # 6 cm step reaches 90 % in ~50 ms with the tuning used in the RTHMT tests [8.1.1]
    "rthmt": {"kv_per_s": 70.0, "velocity_limit_m_per_s": 1.95},
}


@dataclass(frozen=True)
class DriveConfig:
    tuning: str = field("default", check=one_of(*TUNINGS), doc="[8.0.1] / [8.1.1]")
    kv_per_s: float | None = field(None, doc="position loop gain; None: from tuning")
    velocity_limit_m_per_s: float | None = field(None, doc="None: from tuning")
    # Velocity controller Kp after halving [6.5]
    velocity_kp_a_per_m_per_s: float = field(199.9, check=positive, doc="[6.5]")
    # Velocity integral time [assumption: 10 ms; the thesis gives only Kp].
    velocity_ti_s: float = field(0.010, check=positive, doc="[assumption]")
    # AL3806-0000: 282 N continuous at 11.3 A (datasheet) -> 25 N/A.
    force_constant_n_per_a: float = field(24.96, check=positive, doc="AL3806 datasheet")
    peak_force_n: float = field(1400.0, check=positive, doc="[5]")
    continuous_force_n: float = field(287.0, check=positive, doc="[5]")
    # Peak force may be held 3 s from cold (AL3806 datasheet): tau = 3 s (Fp/Fc)^2 ~ 71 s.
    thermal_time_constant_s: float = field(71.0, check=positive, doc="derived from datasheet")
    # Set points (diPosControlValue) count 1e-7 m per bit: the software limits 4 000 000 and
    # 3 500 000 are the 0.4 m and 0.35 m of the rig [C.2, C.4, 5.2.3]. Actual positions
    # (diPosActualValue) count 20 000 bit per mm, 0.5e-7 m per bit [C.6 line 16, the comment
    # '//diPosActualValue 1mm =20 000bit' and the listing's factor 0.5 in x1, x2, motorpos1].
    position_bit_m: float = field(1e-7, check=positive, doc="[C.2-C.4] set points, m per bit")
    actual_position_bit_m: float = field(0.5e-7, check=positive,
                                         doc="[C.6 line 16] actual position, m per bit")
    # The PLC's software limits on the drives' set points and positions (MaxlimitLeftDrive
    # 4 000 000, MaxlimitRightDrive 3 500000 set-point bits [C.2, C.4]); written into the PLC
    # at start-up, and they must lie inside the end switches (rig.end_switch_m).
    software_limit_left_m: float = field(0.4, check=positive, doc="[C.2] mooring drive")
    software_limit_right_m: float = field(0.35, check=positive, doc="[C.4] environmental drive")
    # Raw velocity LSB such that SHR(raw, 12) gives mm/s [assumption; the PLC shifts by 12 C.2].
    velocity_raw_bit_m_per_s: float = field(1e-3 / 4096, check=positive, doc="[assumption]")

    def resolved(self) -> tuple[float, float]:
        tuning = TUNINGS[self.tuning]
        kv = self.kv_per_s if self.kv_per_s is not None else tuning["kv_per_s"]
        vlim = (self.velocity_limit_m_per_s if self.velocity_limit_m_per_s is not None
                else tuning["velocity_limit_m_per_s"])
        return kv, vlim
