"""The parameters the explanation docs talk about, rendered from the keys (rthmt keys): per
block a shipped scenario and the keys it runs with, each with its value there, its unit and
where the value comes from (rthmt_mj/scenario/provenance.py). The docs name a parameter by
its key; its number is in the block, so it follows the code."""
from __future__ import annotations

from pathlib import Path

from studies._common import table

# block -> (shipped scenario, extra --set overrides, keys)
BLOCKS = {
    "actuation": ("disturbance_rejection", ['rig.actuation="force"'], (
        "rig.spring_stiffness_n_per_m", "rig.drive_wagon_mass_kg", "rig.drive_wagon_friction_n",
        "rig.carriage_mass_kg", "actuation.force_kp", "actuation.force_ki_per_s",
        "actuation.link_stiffness_n_per_m", "actuation.link_damping_n_s_per_m",
        "actuation.current_loop_bandwidth_hz", "actuation.loadcell_cutoff_hz",
        "actuation.loadcell_sample_hz", "actuation.cable_admittance_m_per_s_per_n",
        "actuation.pretension_n", "actuation.min_tension_n")),
    "qualification": ("load_tracking", [], (
        "qualification.frequencies_hz", "qualification.force_amplitude_n",
        "qualification.hold_stiffness_n_per_m", "qualification.hold_damping_n_s_per_m")),
    "disturbance": ("disturbance_rejection", [], (
        "qualification.motion_amplitude_m", "qualification.motion_period_s",
        "qualification.motion_periods")),
    "compensation": ("rthmt_regular", [], (
        "link.latency_s", "link.jitter_s", "link.substeps", "link.substep_prediction",
        "rthmt.delay_compensation_order", "rthmt.delay_compensation_spacing_cycles",
        "rthmt.drive_lag_s", "rig.friction_law", "rig.friction_kinetic_n",
        "rig.friction_static_n", "rig.stribeck_velocity_m_per_s",
        "rig.viscous_friction_n_s_per_m", "rthmt.guard_window_s", "rthmt.guard_warn_j",
        "rthmt.guard_trip_j", "rthmt.guard_trip_cycles")),
    "tracking": ("rthmt_decay_in_water", [], None),  # every [tracking] key
    "physics": ("rthmt_regular", [], (
        "rig.presliding_displacement_m", "rig.friction_static_n", "rig.friction_kinetic_n",
        "rig.physics_step_s", "cycle_s", "drive.position_bit_m", "drive.actual_position_bit_m",
        "link.step_s", "link.substeps", "link.latency_s", "link.jitter_s")),
}


def _value(s, key: str):
    section, _, name = key.rpartition(".")
    return getattr(getattr(s, section) if section else s, name)


def _shown(value, unit: str) -> str:
    text = ("none" if value is None else str(value).lower() if isinstance(value, bool)
            else f'"{value}"' if isinstance(value, str) else
            ", ".join(f"{v:g}" for v in value) if isinstance(value, (list, tuple)) else f"{value:g}")
    return f"{text} {unit}".strip() if value is not None else text


def run(out_dir: Path) -> dict:
    from rthmt_mj.scenario import load_scenario
    from rthmt_mj.scenario.keys import keys
    from rthmt_mj.shipped import SCENARIOS_DIR

    rows_of = {r["key"]: r for r in keys()}
    values, render = {}, {}
    for block, (scenario, sets, names) in BLOCKS.items():
        s = load_scenario(SCENARIOS_DIR / f"{scenario}.toml", sets)
        names = names or [k for k in rows_of if k.startswith(f"{block}.")]
        rows = []
        for key in names:
            r = rows_of[key]
            value = _value(s, key)
            values[f"{block}:{key}"] = value
            rows.append([f"`{key}`", _shown(value, r["unit"]), r["source"]])
        render[block] = table([f"key (as `{scenario}` runs it)", "value", "from"], rows)
    return {"values": values, "render": render}
