"""The scenario's schema: what a scenario file may hold, one frozen dataclass per section,
each key with its default, unit (in its name) and documentation (``field(doc=...)``)."""
from __future__ import annotations

from dataclasses import dataclass

from ..config import field, non_negative, one_of, positive
from .design_params import DesignConfig
from ..link.model import LinkConfig
from ..rig.actuation import ActuationConfig
from ..rig.excitation import InputConfig
from ..rig.optical import TrackingConfig
from ..rig.params import DriveConfig, RigConfig
from ..water.params import WaterConfig
KINDS = ("decay", "friction_static", "friction_kinetic", "drive_sine", "drive_step", "rthmt",
         "pullout", "stability_map", "rthmt_2dof", "load_tracking", "disturbance_rejection")
# the actuators' qualification tests (J. Mar. Sci. Eng. 12, 1669, 2024), rthmt_mj/procedures/qualification.py
QUALIFICATION_KINDS = ("load_tracking", "disturbance_rejection")
DRY_KINDS = KINDS[:5]


@dataclass(frozen=True)
class DecayConfig:
    release_offset_m: float = field(0.25, doc="[8.1] pulled out 0.25 m and released")
    # Released by hand: the release point scatters [assumption: 5 mm standard deviation].
    release_scatter_m: float = field(0.005, check=non_negative, doc="[assumption]")
    rest_velocity_m_per_s: float = field(0.002, check=positive,
                                         doc="below this speed for good, the carriage is at rest")


@dataclass(frozen=True)
class FrictionTestConfig:
    # Static: a slow pull until the carriage moves [8.2.1].
    force_ramp_n_per_s: float = field(0.5, check=positive, doc="[assumption] slow pull")
    breakaway_displacement_m: float = field(2e-5, check=positive,
                                            doc="'until a displacement occurred' [8.2.1]")
    # Kinetic: tow at constant speed through a force ring [8.2.2].
    tow_speed_m_per_s: float = field(0.15, check=positive, doc="[8.2.2]")
    tow_distance_m: float = field(0.3, check=positive, doc="each direction [assumption]")
    tow_stiffness_n_per_m: float = field(2000.0, check=positive, doc="tow line + ring [assumption]")
    tow_damping_n_s_per_m: float = field(400.0, check=non_negative,
                                         doc="[assumption] near critical for 15 kg")
    settle_distance_m: float = field(0.1, check=non_negative,
                                     doc="towed distance left out of the mean")


@dataclass(frozen=True)
class SineConfig:
    period_s: float = field(2.0, check=positive, doc="[8.0.1]")
    amplitude_m: float = field(0.05, check=positive, doc="[assumption]")
    drive: str = field("left", check=one_of("left", "right"))
    skip_periods: float = field(1.0, check=non_negative, doc="transient left out")


@dataclass(frozen=True)
class StepConfig:
    step_m: float = field(0.06, doc="600 000 bit [8.0.1]")
    rest_before_s: float = field(0.5, check=non_negative)
    drive: str = field("left", check=one_of("left", "right"))


@dataclass(frozen=True)
class FEMConfig:
    deck: str = field("decks/asgard_b_2line.txt",
                      doc="MoorDyn deck; a relative path is read against the scenario file's "
                          "folder, or against the working directory when given with --set "
                          "(the default is relative to scenarios/)")
    elements_per_line: int = field(0, doc="0: the deck's NumSegs")
    seabed_friction: bool = field(True, doc="the deck's FrictionCoefficient")
    # the numerical substructure: our FEM, or MoorDyn (the OSU test bed's) in a worker
    # process at the deck's own mesh and dtM (elements_per_line does not apply to it)
    backend: str = field("rthmt", check=one_of("rthmt", "moordyn"), doc="rthmt | moordyn")


@dataclass(frozen=True)
class RTHMTConfig:
    # start-up procedure, appendix E (times in s from the start of the run)
    drives_on_s: float = field(0.05, check=non_negative)
    calibrate_s: float = field(0.3, check=non_negative, doc="spring offsets vs force rings")
    start_s: float = field(0.5, check=non_negative, doc="startRTHMT")
    run_s: float = field(0.6, check=non_negative, doc="runRTHMT")
    waves_s: float = field(2.0, check=non_negative, doc="TurnOnWaves (diTime reset)")
    waves: str = field("sine", check=one_of("sine", "series", "none"))
    wave_amplitude_counts: float = field(3.0e6, doc="[C.7] fAmp, right drive counts (advanced: "
                                         "the force keys below say it in newtons)")
    # The sine's force on the floater, k_spring x the environmental drive's amplitude: in N
    # on the rig, or full scale (rthmt_mj.scaling); either sets wave_amplitude_counts
    wave_force_amplitude_n: float | None = field(None, doc="rig scale, N at the floater")
    wave_force_amplitude_full_n: float | None = field(None, doc="full scale, N")
    wave_period_s: float = field(5.0, check=positive, doc="[C.7] fPeriod")
    # 2-DOF rig only (kind rthmt_2dof): the direction the waves travel, from +x towards +y
    wave_heading_deg: float = field(0.0, doc="2-DOF rig: wave direction off the surge axis")
    rampstep_cycles: int = field(10000, doc="[C.5] start ramp of the mooring drive")
    stop_after_trip_s: float = field(1.0, check=non_negative)
    watchdog_cycles: int = field(50, doc="the link watchdog: trip after so many cycles "
                                      "without a new force (0: off) [assumption]")
    plc_sources: str = field("", doc="the PLC's sources: a TwinCAT .plcproj, a folder of "
                             ".TcPOU/.TcGVL/.TcDUT or .st files ('': the rig's .st files)")
    # the PLC's engine (rthmt_mj/plc/flat.py): the interpreter is the reference (--watch,
    # --trace and the tests run on it); "compiled" runs the same ST as numba code over a flat
    # process image, equal to the interpreter scan by scan on the shipped rigs
    # (tests/test_plc_compiled.py), and refuses, naming the ST file:line, what it cannot take.
    # Default interpreted: the equality is tested on the shipped scenarios, not on every ST.
    plc_engine: str = field("interpreted", check=one_of("interpreted", "compiled"),
                            doc="interpreted | compiled: the PLC's engine (compiled: the ST "
                            "as numba code, equal to the interpreter scan by scan on the "
                            "shipped rigs; refuses what it cannot take with its file:line)")
    friction_compensation: bool = field(False, doc="PLC feed-forward of Coulomb friction")
    friction_compensation_n: float = field(3.40, check=non_negative, doc="[table 8.1] kinetic")
    # delay compensation (issue 17, docs/explanation/compensation.md), each an ST function block:
    # (a) polynomial extrapolation of the surge sent to the FEM (MAIN.fbSurgePredictor)
    delay_compensation: bool = field(False, doc="(a) PLC extrapolation of the surge to the FEM")
    delay_compensation_order: int = field(2, doc="(a) polynomial order, 1 to 3")
    delay_compensation_spacing_cycles: int = field(8, doc="(a) cycles between its samples "
                                                          "(8: the link step)")
    delay_compensation_s: float = field(0.0, check=non_negative,
                                        doc="(a) horizon; 0: the loop delay the PLC measures")
    # (b) feed-forward of the mooring drive: the inverse of its identified first-order lag
    drive_feedforward: bool = field(False, doc="(b) PLC phase lead for the mooring drive")
    drive_lag_s: float = field(0.0133, check=non_negative,
                               doc="(b) the drive's tau [identified: drive_sine with the RTHMT "
                                   "tuning, 13.28 ms lag at 0.5 Hz; docs/explanation/compensation.md]")
    # (c) adaptive: the drive's gain and delay identified online (Chae et al. 2013)
    adaptive_compensation: bool = field(False, doc="(c) PLC adaptive time-series compensator")
    # friction: an online estimate replaces friction_compensation_n (then its start value)
    friction_estimator: bool = field(False, doc="estimate the carriage friction online")
    # the online stability guard (MAIN.fbGuard, TripCause 10) [choice: thresholds calibrated
    # on instability.toml and rthmt_regular.toml seed 0, docs/explanation/compensation.md]
    stability_guard: bool = field(False, doc="energy-based stability guard, trip cause 10")
    guard_window_s: float = field(1.0, check=positive, doc="the guard's leak time constant")
    guard_warn_j: float = field(0.015, check=non_negative, doc="warning threshold (J)")
    guard_trip_j: float = field(0.03, check=non_negative, doc="trip threshold (J)")
    guard_trip_cycles: int = field(20, doc="cycles above the trip threshold before it trips")
    decay_release_m: float = field(0.0, doc="pull the carriage out by this much from run_s, "
                                             "hold 1 s, release (0: no decay)")
    decay_pull_s: float = field(3.0, check=positive, doc="duration of the slow pull-out")
    # a decay on every coupled DOF of the package (issue 37): the pull per DOF in the order of
    # [[coupled]] (the 2-DOF rig: surge, sway), each pulled, held and released together;
    # given, it replaces decay_release_m
    decay_release_dof_m: list[float] = field([], doc="per coupled DOF: its pull (m)")
    # a force on the floater per coupled DOF by its name (issue 37, rthmt_mj/rig/excitation.py):
    # [[rthmt.inputs]] dof = "sway", kind = "sine", amplitude_n, frequency_hz, start_s, ...
    inputs: list[InputConfig] = field([], doc="force inputs per coupled DOF (sine, step, file)")
    # irregular sea (waves = "series"): JONSWAP, full scale, first order + slow drift
    hs_full_m: float = field(14.7, check=positive, doc="[table 4.2]")
    tp_full_s: float = field(17.2, check=positive, doc="[table 4.2]")
    jonswap_gamma: float = field(3.3, check=positive, doc="[assumption] DNV default")
    env_force_amplitude_n: float = field(15.0, check=positive,
                                         doc="rig force of a 1-sigma wave force [assumption]")


@dataclass(frozen=True)
class ReferenceConfig:
    enabled: bool = field(True)
    fem_step_s: float = field(0.004, check=positive, doc="model time")


@dataclass(frozen=True)
class PulloutConfig:
    step_m: float = field(0.0002, check=positive, doc="surge increment per cycle (model)")
    max_offset_m: float = field(1.0, check=positive, doc="model scale; 30 m full scale")
    settle_cycles: int = field(50, doc="cycles held at each recorded offset")
    record_every_m: float = field(0.1, check=positive, doc="model scale")


@dataclass(frozen=True)
class MapConfig:
    """The stability map: at each latency, bisection on the carriage mass between
    mass_min_kg and mass_max_kg down to mass_tolerance_kg; a probe is stable when its run of
    duration_s completes without a trip and the command force's oscillation in the loop's
    band stays below oscillation_limit_n (0: trips only)."""
    latencies_s: list[float] = field([0.0, 0.004, 0.008, 0.016, 0.024])
    mass_min_kg: float = field(0.25, check=positive)
    mass_max_kg: float = field(40.0, check=positive)
    mass_tolerance_kg: float = field(0.25, check=positive, doc="issue 14 item 8")
    duration_s: float = field(8.0, check=positive)
    # K(iw) for the linear model: the amplitude of the forced oscillation, full scale
    # [assumption: 0.1 m, 3 mm on the rig, the size of the runaway's start]
    stiffness_amplitude_full_m: float = field(0.1, check=positive)
    # A loop whose runaway grows slowly, or settles in a limit cycle, completes a short probe
    # without a trip (measured, RTHMT tuning, 32 ms: 11 kg holds a 3 Hz oscillation of 7.8 N
    # RMS in the command, 40 % of the wave force, for 10 s without tripping). Unstable also:
    # the RMS of the command (GVL.FromJava) band-passed to oscillation_band_hz over the
    # probe's last wave period above oscillation_limit_n [choice: 2 N, 11 % of the C.7 sine's
    # 18.3 N; measured in these probes: friction kicks of stable loops 1.1-1.6 N, growing or
    # limit-cycling loops 2.5-7.8 N]
    oscillation_limit_n: float = field(2.0, check=non_negative)
    oscillation_band_hz: list[float] = field([2.0, 8.0], doc="the runaway's band, 2.7-4.5 Hz")
    # How a probe is judged: "oscillation" (above: a trip, or the band's RMS over the last
    # wave period above oscillation_limit_n; the waves keep a stable loop moving) or "growth"
    # (a trip, or the band's oscillation growing: its RMS over 1 s windows from 4 s rises,
    # procedures.rthmt.loop_band_growth, faster than growth_limit_per_s) for a rig without a
    # wave maker, whose probes are excited by a decay's pull and whose stable loops ring down
    criterion: str = field("oscillation", check=one_of("oscillation", "growth"),
                           doc="oscillation (waves) | growth (a decay)")
    # [choice: 0, growing at all is unstable]
    growth_limit_per_s: float = field(0.0, doc="criterion growth: the largest stable rate")
    # criterion growth: a kick starts the loop band's oscillation at a known size, well above
    # the noise floor the encoder's counts make, so that its envelope is measured, not the
    # noise's (procedures.rthmt.kicked_growth): at kick_s two short pushes of the floater,
    # kick_gap_s apart and opposite (no net impulse: the slow mode on the lines stays quiet),
    # each a velocity step of kick_m_per_s (0: no kick, the growth from whatever excites it)
    kick_m_per_s: float = field(0.0, check=non_negative, doc="model scale [choice]")
    kick_s: float = field(3.0, check=positive, doc="run time; after the release [choice]")
    kick_gap_s: float = field(0.2, check=positive, doc="half the loop band's period [choice]")


@dataclass(frozen=True)
class QualificationConfig:
    """The actuators' two benchmark tests (J. Mar. Sci. Eng. 12, 1669, 2024). load_tracking:
    the floater held, stepped sines of force at ``frequencies_hz`` (model scale); gain and phase
    of the measured force against the commanded one. disturbance_rejection: the floater moved
    through a sine of ``motion_amplitude_m`` at ``motion_period_s`` while the actuation is asked
    for ``constant_force_n``; the force error's RMS, peak and spectrum."""
    frequencies_hz: list[float] = field([0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 3.0, 5.0],
                                        doc="model scale, 0.05-5 Hz (issue 18)")
    force_amplitude_n: float = field(2.0, check=positive,
                                     doc="[assumption] the size of the rig's mooring forces")
    periods_per_frequency: float = field(3.0, check=positive, doc="periods fitted per sine")
    settle_s: float = field(0.5, check=non_negative, doc="left out after each change")
    # the floater held: a stiff, well damped grip [assumption: 2e5 N/m, 2000 N s/m]
    hold_stiffness_n_per_m: float = field(2.0e5, check=positive, doc="[assumption]")
    hold_damping_n_s_per_m: float = field(2.0e3, check=non_negative, doc="[assumption]")
    # the large motion: 0.15 m at 2 s (4.5 m at 11 s full scale at the dry rig's 1:30)
    # [assumption: a large surge inside the springs' linear range and the +-0.4 m limit]
    motion_amplitude_m: float = field(0.15, check=positive, doc="[assumption]")
    motion_period_s: float = field(2.0, check=positive, doc="[assumption]")
    motion_periods: float = field(4.0, check=positive, doc="full-amplitude periods measured")
    constant_force_n: float = field(0.0, doc="the force asked during the motion")
    start_s: float = field(1.0, check=non_negative, doc="after appendix E's start-up")


@dataclass(frozen=True)
class ScaleConfig:
    """Model to full scale (rthmt_mj.scaling does the converting). The dry rig's PLC uses the
    thesis' non-physical pair [5.2.3, C.1]; a Froude-scaled hull in fresh water uses lambda
    and lambda (1025 / 1000)^(1/3). The twin writes both into the PLC (scaleDisp,
    scaleForce) at start-up."""
    length: float = field(30.0, check=positive, doc="[C.1] scaleDisp")
    force: float = field(34.0, check=positive, doc="[C.1] scaleForce")


@dataclass(frozen=True)
class Scenario:
    kind: str = field("decay", check=one_of(*KINDS))
    name: str = field("")
    description: str = field("")
    duration_s: float = field(20.0, check=positive)
    cycle_s: float = field(0.001, check=positive, doc="PLC cycle [6.2.6]")
    seed: int = field(0)
    rig: RigConfig = field(RigConfig())
    drive: DriveConfig = field(DriveConfig())
    decay: DecayConfig = field(DecayConfig())
    friction: FrictionTestConfig = field(FrictionTestConfig())
    sine: SineConfig = field(SineConfig())
    step: StepConfig = field(StepConfig())
    fem: FEMConfig = field(FEMConfig())
    link: LinkConfig = field(LinkConfig())
    rthmt: RTHMTConfig = field(RTHMTConfig())
    reference: ReferenceConfig = field(ReferenceConfig())
    pullout: PulloutConfig = field(PulloutConfig())
    map: MapConfig = field(MapConfig())
    scale: ScaleConfig = field(ScaleConfig())
    water: WaterConfig = field(WaterConfig())
    # the floater's surge sensor: encoder on the rail, optical tracking (QTM) in water
    tracking: TrackingConfig = field(TrackingConfig())
    # where `rthmt design` turns a line from pass to warn to fail (rthmt_mj/design)
    design: DesignConfig = field(DesignConfig())
    # the mooring actuation (issue 18): the thesis' springs, a force-controlled drive, cables
    actuation: ActuationConfig = field(ActuationConfig())
    qualification: QualificationConfig = field(QualificationConfig())


