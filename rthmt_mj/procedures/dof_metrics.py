"""The criteria of a run with N coupled degrees of freedom (N >= 2; one DOF:
rthmt_mj.procedures.rthmt.rthmt_metrics, whose keys J1_ms, J2_pct, ... stay as they were), per DOF,
each key named by the DOF's axis letter as the 2-DOF rig's were: J1_x_ms, J2_y_pct, J4_x_pct,
J5_y_pct, command_spring_rms_error_ratio_x, lag_parts_x_ms, surge_rms_m, sway_rms_m,
fem_force_x_rms_full_n.

J1-J3 as rthmt_mj.procedures.criteria defines them (desired: a fresh FEM along the floater's
recorded positions; achieved: the rings as the PLC combines them, ring_mooring_<a>_n, where
the drives on that axis have rings, else the springs' true force, force_achieved_<a>_n), J4/J5
against the numerical reference (rthmt_mj.loop.reference.simulate, a point mass per DOF with
the mass that moves along it, from the FEM's start, with the decay's hand and the force
inputs; no friction, no link, ideal actuators).
"""
from __future__ import annotations

import numpy as np

from ..scenario import Scenario
from . import criteria
from ..loop.hybrid import HybridResult, fem_system
from ..loop.hand import decay_pulls
from ..loop.reference import GrippedMass, desired_force, simulate
from ..loop.rows import AXIS_LETTERS, DOF_NAMES, axis_drives
from ..rig.excitation import dof_input_series
from ..rig.package import package_of


def dofs(package) -> list[tuple[int, str, str]]:
    """(FEM axis, axis letter, DOF name) of each coupled DOF."""
    return [(c.axis, AXIS_LETTERS[c.axis], DOF_NAMES[c.axis]) for c in package.coupled]


def achieved_channel(package, axis: int, letter: str) -> str:
    """The achieved force the criteria judge along ``axis``: the force rings' reading where
    the package's drives on that axis have rings, else the springs' true force (a rig
    without load cells; as the 1-DOF procedures.rthmt.achieved_channel)."""
    rings = any(d.signals.get("ring") for d in package.drives if d.axis == axis)
    return f"ring_mooring_{letter}_n" if rings else f"force_achieved_{letter}_n"


def dof_reference(s: Scenario, hybrid, result: HybridResult, data: dict) -> dict:
    """The numerical reference from the start of RTHMT and J4/J5 per DOF against it; the
    environmental forces are the springs' share that each DOF's environmental drive puts on
    the floater (k times its displacement) and the scenario's force inputs ([[rthmt.inputs]])."""
    t = data["t_s"]
    # from the FEM's start (where the twin's FEM starts, its lines at rest), the floater held
    # until it is coupled at runRTHMT, then free, with the decay's hand pulling it as the
    # twin's (GrippedMass): the same excitation, so that the lines' state at the release is
    # the pull's, not a fresh static one
    start_s = result.start_time_s if result.start_time_s else result.run_time_s
    i0 = int(np.searchsorted(t, start_s + 0.5 * s.cycle_s))
    # J4/J5 judge from the release of a decay's pull (the hand holds the floater until then),
    # as the 1-DOF reference (procedures/rthmt.py), else from runRTHMT
    judge_s = result.release_time_s if result.release_time_s is not None else result.run_time_s
    j0 = int(np.searchsorted(t, judge_s + 0.5 * s.cycle_s))
    end = result.trip_time_s if result.trip_time_s is not None else t[-1]
    stop = int(np.searchsorted(t, end)) - j0
    if not s.reference.enabled or stop < 100 or j0 < i0:
        return {}
    pkg = hybrid.package
    springs = hybrid.rig.model.springs
    env = np.zeros((len(t) - i0, len(pkg.coupled)))
    for j, c in enumerate(pkg.coupled):
        i_env = axis_drives(pkg, c.axis)[1]
        if i_env is not None:
            x = data[f"drive_{pkg.drives[i_env].name}_m"]
            env[:, j] = springs[i_env].stiffness_n_per_m * (x[i0:] - x[i0])
    # the scenario's force inputs, as the loop applied them: the cycle from the sample at t
    # pushed with the input at t (rthmt_mj/rig/excitation.py)
    env += dof_input_series(s, pkg, t[i0:])
    names = dofs(pkg)
    start = [float(data[f"{name}_m"][i0]) for _, _, name in names]
    # the reference's step k is the twin's cycle from t[i0] + k dt (rows are stamped at a
    # cycle's end); the loop's hand grips at runRTHMT's cycle
    hold = int(round((result.run_time_s - t[i0]) / s.cycle_s))
    pulls = decay_pulls(s, len(pkg.coupled))
    floaters = [GrippedMass(m, x, hold, p, s.rthmt.decay_pull_s, float(t[i0]), s.cycle_s)
                for m, x, p in zip(hybrid.rig.axis_mass_kg, start, pulls)]
    ref = simulate(fem_system(s), floaters, start, env, s.cycle_s, s.reference.fem_step_s,
                   hybrid.scales, x0_coupled=hybrid.x0_coupled,
                   axes=[c.axis for c in pkg.coupled])
    out = {"t_s": t[i0:], **{f"{name}_m": ref[:, j] for j, (_, _, name) in enumerate(names)}}
    m = {}
    # J4/J5 over the window of J1-J3 (after the start ramp, up to a trip) from judge_s
    w = t[j0:j0 + stop] >= result.run_time_s + s.rthmt.rampstep_cycles * s.cycle_s
    for j, (_, a, name) in enumerate(names):
        r = criteria.response(data[f"{name}_m"][j0:j0 + stop][w],
                              ref[j0 - i0:j0 - i0 + stop, j][w])
        m[f"J4_{a}_pct"], m[f"J5_{a}_pct"] = r["J4_pct"], r["J5_pct"]
    return {"metrics": m, "series": out}


def dof_metrics(s: Scenario, result: HybridResult, data: dict, hybrid=None) -> dict:
    """J1-J3 per DOF (with ``hybrid``, the built run: its FEM start and scales), the
    command against the springs as command_spring_* diagnostics, the motion's RMS."""
    t = data["t_s"]
    m = {"outcome": result.outcome, "trip_cause": result.trip_cause,
         "trip_time_s": result.trip_time_s, "drives_off_time_s": result.drives_off_time_s,
         "fem_error": result.fem_error, "fem_steps": result.fem_steps,
         "wave_heading_deg": s.rthmt.wave_heading_deg,
         "start_up": [f"{ts:.3f} s {name}" for ts, name in result.sequence]}
    ramp_end = result.run_time_s + s.rthmt.rampstep_cycles * s.cycle_s
    end = result.trip_time_s if result.trip_time_s is not None else t[-1]
    w = (t >= ramp_end) & (t <= end)
    if w.sum() > 1000:
        names = dofs(hybrid.package) if hybrid is not None else [
            (a, AXIS_LETTERS[a], DOF_NAMES[a]) for a in range(len(DOF_NAMES))
            if f"{DOF_NAMES[a]}_m" in data]
        stop_i = int(np.searchsorted(t, end, side="right"))
        desired = None
        if hybrid is not None:
            start = result.start_time_s + s.cycle_s
            i0 = int(np.searchsorted(t, start - 1e-9))
            pos = np.column_stack([data[f"carriage_{a}_m"] for _, a, _ in names])[:stop_i]
            enc = np.column_stack([data[f"{name}_m"] for _, _, name in names])[:stop_i]
            pos = pos - np.median(pos[i0:] - enc[i0:], axis=0)  # the encoders' frame
            desired = desired_force(fem_system(s), t[:stop_i], pos, start,
                                    s.link.step_s / s.link.substeps, hybrid.scales,
                                    x0_coupled=hybrid.x0_coupled,
                                    axes=tuple(axis for axis, _, _ in names))
            desired = desired.reshape(len(desired), -1)
        ww = w[:stop_i] & (np.isfinite(desired[:, 0]) if desired is not None else True)
        package = hybrid.package if hybrid is not None else package_of(s.rig)
        for j, (axis, a, name) in enumerate(names):
            cmd = data[f"force_command_{a}_n"][:stop_i][ww]
            ach = data[f"force_achieved_{a}_n"][:stop_i][ww]
            m[f"{name}_rms_m"] = float(np.std(data[f"{name}_m"][w]))
            m[f"fem_force_{a}_rms_full_n"] = float(np.std(data[f"fem_force_{a}_full_n"][w]))
            for key, value in criteria.command_spring_diagnostics(cmd, ach, s.cycle_s).items():
                m[f"{key}_{a}"] = value
            if desired is not None:
                ring = data[achieved_channel(package, axis, a)][:stop_i][ww]
                for key, value in criteria.tracking(desired[ww, j], ring, s.cycle_s).items():
                    m[key.replace("_ms", f"_{a}_ms").replace("_pct", f"_{a}_pct")] = value
                # J1's parts along the chain (diagnostics, as the 1-DOF lag_parts_ms)
                m[f"lag_parts_{a}_ms"] = criteria.lag_parts(desired[ww, j], cmd, ach, ring,
                                                            s.cycle_s)
    m["simulated_time_s"] = float(t[-1])
    return m
