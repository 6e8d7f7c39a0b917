"""The dry-rig tests of thesis ch. 8: decay, static and kinetic friction, drive sine and step.

Each ``run_*`` drives a DryBench for the scenario and returns the metrics from the recorded series.
"""
from __future__ import annotations

import math

import numpy as np

from . import criteria
from . import dry_metrics as metrics
from ..scenario import DECAY_HOLD_S
from .dry_bench import CHANNELS, DryBench


def _series(bench: DryBench, read) -> dict[str, np.ndarray]:
    """The recorded columns, from memory or from the parts on disk."""
    if bench.rows is not None:
        columns = list(zip(*bench.rows))
        return {name: np.asarray(col) for name, col in zip(CHANNELS, columns)}
    bench.writer.flush()
    table = read(bench.writer.folder)
    return {k: table.column(k).to_numpy() for k in table.column_names}


def run_decay(bench: DryBench, read) -> dict:
    s = bench.scenario
    rig = bench.rig
    bench.set_targets(0.0, 0.0)  # drives hold where they were zeroed
    bench.run_for(DECAY_HOLD_S)
    offset = s.decay.release_offset_m + bench.rng.normal(0.0, s.decay.release_scatter_m)
    release_at = rig.model.carriage_position_m() + offset
    rig.place_carriage(release_at)
    rig.check_springs_at_start()
    t_release = rig.time_s
    bench.run_for(s.duration_s - DECAY_HOLD_S)
    data = _series(bench, read)
    result = metrics.decay_metrics(data["t_s"], data["surge_m"], t_release,
                                   s.decay.rest_velocity_m_per_s, s.cycle_s)
    result["release_offset_m"] = offset
    ext = np.abs(result["extremes_m"])
    if len(ext) >= 3:
        result["decrement_per_period_m"] = float(np.mean(ext[:-2] - ext[2:]))
    k_total = 2 * s.rig.spring_stiffness_n_per_m
    result["coulomb_decrement_per_period_m"] = 4 * s.rig.friction_kinetic_n / k_total
    mass = s.rig.carriage_mass_kg
    hydro = rig.model.hydro
    if hydro is not None:  # a hull: its surge added mass moves with it
        mass += hydro.added_mass_surge_kg
        result["added_mass_surge_kg"] = hydro.added_mass_surge_kg
    result["analytic_period_s"] = 2 * math.pi * math.sqrt(mass / k_total)
    # the same measure as for the RTHMT decays (rthmt_mj.procedures.criteria), about the springs'
    # equilibrium
    after = data["t_s"] > t_release
    result["damping_ratio"] = criteria.damping_ratio(
        data["t_s"][after], data["carriage_position_m"][after], rig.spring_equilibrium_m())
    return result


def _pull_until_breakaway(bench: DryBench, direction: float) -> float:
    s = bench.scenario
    rig = bench.rig
    start = rig.model.carriage_position_m()
    rate = s.friction.force_ramp_n_per_s * s.cycle_s
    force = 0.0
    limit_cycles = int(60.0 / s.cycle_s)
    for _ in range(limit_cycles):
        force += rate
        rig.external_force_n = direction * force
        bench.cycle()
        if abs(rig.model.carriage_position_m() - start) > s.friction.breakaway_displacement_m:
            rig.external_force_n = 0.0
            return force
    rig.external_force_n = 0.0
    return float("nan")


def run_friction_static(bench: DryBench, read) -> dict:
    bench.run_for(0.2)
    forward = _pull_until_breakaway(bench, +1.0)
    bench.run_for(1.0)
    backward = _pull_until_breakaway(bench, -1.0)
    bench.run_for(0.5)
    return {"static_friction_n": 0.5 * (forward + backward),
            "static_friction_forward_n": forward, "static_friction_backward_n": backward}


def _tow(bench: DryBench, direction: float) -> list[float]:
    s = bench.scenario
    f = s.friction
    rig = bench.rig
    x_tow = rig.model.carriage_position_m()
    start = x_tow
    v_tow = direction * f.tow_speed_m_per_s
    forces = []
    n = int(round(f.tow_distance_m / f.tow_speed_m_per_s / s.cycle_s))
    for _ in range(n):
        x_tow += v_tow * s.cycle_s
        x = rig.model.carriage_position_m()
        v = rig.model.carriage_velocity_m_per_s()
        rig.external_force_n = f.tow_stiffness_n_per_m * (x_tow - x) + f.tow_damping_n_s_per_m * (v_tow - v)
        bench.cycle()
        if abs(x_tow - start) > f.settle_distance_m:
            forces.append(rig.external_force_n)
    rig.external_force_n = 0.0
    return forces


def run_friction_kinetic(bench: DryBench, read) -> dict:
    bench.run_for(0.2)
    forward = _tow(bench, +1.0)
    bench.run_for(0.5)
    backward = _tow(bench, -1.0)
    bench.run_for(0.5)
    fwd, bwd = float(np.mean(forward)), float(-np.mean(backward))
    return {"kinetic_friction_n": 0.5 * (fwd + bwd), "kinetic_friction_forward_n": fwd,
            "kinetic_friction_backward_n": bwd}


def run_drive_sine(bench: DryBench, read) -> dict:
    s = bench.scenario
    c = s.sine
    n = int(round(s.duration_s / s.cycle_s))
    for i in range(n):
        x = c.amplitude_m * math.sin(2 * math.pi * (i + 1) * s.cycle_s / c.period_s)
        bench.set_targets(x, 0.0) if c.drive == "left" else bench.set_targets(0.0, x)
        bench.cycle()
    data = _series(bench, read)
    keep = data["t_s"] >= c.skip_periods * c.period_s
    side = c.drive
    lag = metrics.lag_ms(data[f"target_{side}_m"][keep], data[f"drive_{side}_m"][keep], s.cycle_s)
    return {"lag_ms": lag}


def run_drive_step(bench: DryBench, read) -> dict:
    s = bench.scenario
    c = s.step
    bench.set_targets(0.0, 0.0)
    bench.run_for(c.rest_before_s)
    side = c.drive
    start = bench.rig.model.drive_positions_m()[0 if side == "left" else 1]
    t_step = bench.rig.time_s
    bench.set_targets(c.step_m, 0.0) if side == "left" else bench.set_targets(0.0, c.step_m)
    bench.run_for(max(s.duration_s - c.rest_before_s, 0.2))
    data = _series(bench, read)
    # the command takes effect in the cycle after t_step
    rise = metrics.rise_time_90_ms(data["t_s"], data[f"drive_{side}_m"], t_step, start, c.step_m)
    return {"rise_time_90_ms": rise}
