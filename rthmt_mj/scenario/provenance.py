"""Where each scenario key's default comes from (issue 30 item 6), one of:

* ``thesis``: a section, table, figure or listing of the thesis ([8.1.2], [table 8.1], [C.6]);
* ``calibration``: set so that the twin meets a target; the target is then no validation of
  the twin (docs/VALIDATION.md lists the calibrations apart);
* ``assumption``: a value the thesis does not give, taken from general knowledge;
* ``choice``: how a run or an analysis is set up (its length, its output, a method's knob);
* ``source``: another document (a datasheet, DNV-RP-C205).

A key's source is the first tag of its documentation (``rthmt keys``) that names one, unless
CALIBRATIONS or KEYS below says it; `rthmt keys --calibrated` lists CALIBRATIONS."""
from __future__ import annotations

import re

KINDS = ("thesis", "calibration", "assumption", "choice", "source")

# key -> (the target it was calibrated on, where the calibration is made or written down)
CALIBRATIONS = {
    "drive.tuning": (
        "'default': the 2 s sine's ~3 ms lag and the 6 cm step's 90 % in ~31 ms [8.0.1]; "
        "'rthmt': the 6 cm step's 90 % in ~50 ms [8.1.1]",
        "rthmt_mj/rig/params.py TUNINGS (kv_per_s, velocity_limit_m_per_s); tests/test_drive.py"),
    "drive.kv_per_s": ("as drive.tuning (None takes the tuning's)", "rthmt_mj/rig/params.py"),
    "drive.velocity_limit_m_per_s": ("as drive.tuning (None takes the tuning's)",
                                     "rthmt_mj/rig/params.py"),
    "link.jitter_s": ("the force's holds in the PLC, 3-6 ms, 4 on average [8.2.3]",
                      "tests/test_rthmt_loop.py::test_link_holds_the_force_3_to_6_cycles_4_on_average"),
    "rthmt.drive_lag_s": ("the twin's own mooring-drive lag at 0.5 Hz with the RTHMT tuning "
                          "(drive_sine)", "docs/explanation/compensation.md"),
    "rthmt.guard_window_s": ("the shipped instability trips, rthmt_regular (seed 0) does not",
                             "docs/explanation/compensation.md"),
    "rthmt.guard_warn_j": ("as rthmt.guard_window_s", "docs/explanation/compensation.md"),
    "rthmt.guard_trip_j": ("as rthmt.guard_window_s", "docs/explanation/compensation.md"),
    "rthmt.guard_trip_cycles": ("as rthmt.guard_window_s", "docs/explanation/compensation.md"),
    "actuation.force_kp": ("the twin's load tracking test at 0.5, 2, 5 Hz: the least phase "
                           "without hunting", "studies/force_loop_tuning.py"),
    "actuation.force_ki_per_s": ("as actuation.force_kp", "studies/force_loop_tuning.py"),
}

CHOICE = ("choice", "how the run or its analysis is set up")
# keys whose documentation names no source
KEYS = {
    **{k: CHOICE for k in (
        "kind", "name", "description", "duration_s", "seed", "rig.package", "rig.model",
        "rig.actuation", "rig.springs_attached", "decay.rest_velocity_m_per_s",
        "friction.settle_distance_m", "sine.drive", "sine.skip_periods", "step.rest_before_s",
        "step.drive", "fem.deck", "fem.elements_per_line", "fem.backend",
        "link.drop_probability", "link.late_probability", "link.late_s", "link.fault",
        "link.fault_time_s", "rthmt.waves", "rthmt.wave_force_amplitude_n",
        "rthmt.wave_force_amplitude_full_n", "rthmt.wave_heading_deg",
        "rthmt.stop_after_trip_s", "rthmt.plc_sources", "rthmt.plc_engine",
        "rthmt.friction_compensation",
        "rthmt.delay_compensation", "rthmt.delay_compensation_order",
        "rthmt.delay_compensation_spacing_cycles", "rthmt.delay_compensation_s",
        "rthmt.drive_feedforward", "rthmt.adaptive_compensation", "rthmt.friction_estimator",
        "rthmt.stability_guard", "rthmt.decay_release_m", "rthmt.decay_release_dof_m", "rig.drives",
        "rig.coupled", "rthmt.inputs",
        "rthmt.decay_pull_s", "map.criterion",
        "reference.enabled", "reference.fem_step_s", "pullout.step_m", "pullout.max_offset_m",
        "pullout.settle_cycles", "pullout.record_every_m", "map.latencies_s", "map.mass_min_kg",
        "map.mass_max_kg", "map.mass_tolerance_kg", "map.duration_s", "map.oscillation_band_hz",
        "water.waves", "water.components", "water.waves_start_s", "water.ramp_s",
        "tracking.sensor", "tracking.filter", "design.band_points", "design.forcing_points",
        "actuation.force_loop", "actuation.velocity_feedforward", "qualification.frequencies_hz",
        "qualification.periods_per_frequency", "qualification.settle_s",
        "qualification.motion_periods", "qualification.constant_force_n",
        "qualification.start_s", "link.substep_prediction")},
    # the start-up sequence's times: appendix E's order, the times the twin's
    "rthmt.drives_on_s": ("thesis", "appendix E (the order; the times are the twin's)"),
    "rthmt.calibrate_s": ("thesis", "appendix E"),
    "rthmt.start_s": ("thesis", "appendix E"),
    "rthmt.run_s": ("thesis", "appendix E"),
    "rthmt.waves_s": ("thesis", "appendix E (TurnOnWaves)"),
    "rig.stribeck_peak_n": ("assumption", "0: the stick model's breakaway, friction_static_n"),
    "drive.force_constant_n_per_a": ("source", "AL3806 datasheet"),
    "drive.thermal_time_constant_s": ("source", "derived from the AL3806 datasheet"),
    "fem.seabed_friction": ("thesis", "4.3 (the decks' friction 0.6)"),
    "water.density_kg_per_m3": ("assumption", "fresh water in the basin"),
}

TAG = re.compile(r"\[([^\]]+)\]")
THESIS_REF = re.compile(r"^(table |fig\. |ch\. |appendix |derived from )?"
                        r"([A-E]\.\d+|\d+(\.\d+)*)\b", re.I)


def from_doc(doc: str) -> tuple[str, str] | None:
    """(kind, detail) from the first bracketed tag of a key's doc that names a source."""
    for tag in TAG.findall(doc):
        t = tag.strip()
        low = t.lower()
        if low.startswith("assumption"):
            return "assumption", t
        if low.startswith("choice"):
            return "choice", t
        if low.startswith(("calibrat", "identified")):
            return "calibration", t
        if low.startswith("dnv"):
            return "source", t
        if THESIS_REF.match(low):
            return "thesis", t
    return None


def provenance(key: str, doc: str) -> tuple[str, str] | None:
    if key in CALIBRATIONS:
        return "calibration", CALIBRATIONS[key][0]
    if key in KEYS:
        return KEYS[key]
    return from_doc(doc)
