"""What the hybrid loop (rthmt_mj.loop.hybrid) records every PLC cycle: the channel layout
of a rig package and the row of one cycle, model scale.

One coupled degree of freedom (the dry rig, the hull in water, the actuation variants):
``CHANNELS``, the names the tests, recorders and reports use (surge_m, force_command_n, ...).

N coupled degrees of freedom (rig.toml [[coupled]], N >= 2), each named by its FEM axis:
x surge, y sway, z heave (``DOF_NAMES``; <a> below is the axis letter, <dof> its name):

    t_s                      the rig's clock
    <dof>_m                  per DOF: the position the PLC measures ([[coupled]] position)
    force_command_<a>_n      per DOF: the force the PLC commands ([[coupled]] command)
    force_achieved_<a>_n     per DOF: the springs' true force on the floater along a, each
                             towards its drive's side, less the environmental drives' share
                             (k times the travel since startRTHMT; rthmt_mj/rig/springs.py)
    fem_force_<a>_full_n     per DOF: the FEM's newest force along a, full scale
    drive_<name>_m           per drive ([[drives]] name): its position
    target_<name>_m          per drive: its set point (the PLC's target counts times
                             drive.position_bit_m)
    spring_<name>_n          per drive: its spring's true tension
    input_force_<a>_n        per DOF: the scenario's force input on the floater along a
                             ([[rthmt.inputs]], rthmt_mj/rig/excitation.py; the decay's hand
                             not in it)
    link_new, trip           a new force arrived this cycle; the PLC's trip
    ring_mooring_<a>_n       per DOF: the force rings as the PLC combines them (achieved force
                             of the benchmark)
    carriage_<a>_m           per DOF: the floater's true position, rig coordinates

The 2-DOF rig's (rigs/2dof) are these with N = 2: surge_m, sway_m, force_command_x_n, ...
"""
from __future__ import annotations

from ..rig.package import DOF_NAMES
from ..rig.springs import axis_force

CHANNELS = {
    "t_s": "f8", "surge_m": "f8", "carriage_position_m": "f8", "carriage_velocity_m_per_s": "f8",
    "drive_left_m": "f8", "drive_right_m": "f8", "target_left_m": "f8", "target_right_m": "f8",
    "force_command_n": "f8", "force_achieved_n": "f8", "spring_left_n": "f8",
    "spring_right_n": "f8", "ring_left_n": "f8", "ring_right_n": "f8",
    "ring_mooring_n": "f8", "fem_force_full_n": "f8", "surge_sent_full_m": "f8",
    "link_new": "u1", "link_delay_ms": "f8", "trip": "u1", "status_left": "u2",
    "status_right": "u2", "friction_bound_n": "f8",
    "heave_m": "f8", "pitch_rad": "f8", "water_surge_n": "f8",  # the hull's (0 for the carriage)
    "tracker_x_m": "f8",  # the newest optical frame's surge at the PLC (NaN: none, dropout)
    "surge_true_m": "f8",  # the floater's true surge from its rest (no sensor)
}

AXIS_LETTERS = "xyz"


def dof_channels(package) -> dict:
    """The N-DOF layout of ``package`` (the module docstring)."""
    axes = [AXIS_LETTERS[c.axis] for c in package.coupled]
    names = [DOF_NAMES[c.axis] for c in package.coupled]
    out = {"t_s": "f8"}
    out.update({f"{n}_m": "f8" for n in names})
    for pattern in ("force_command_{}_n", "force_achieved_{}_n", "fem_force_{}_full_n"):
        out.update({pattern.format(a): "f8" for a in axes})
    out.update({f"drive_{d.name}_m": "f8" for d in package.drives})
    out.update({"link_new": "u1", "trip": "u1"})
    out.update({f"ring_mooring_{a}_n": "f8" for a in axes})
    out.update({f"carriage_{a}_m": "f8" for a in axes})
    # per drive its set point and its spring's true tension
    out.update({f"target_{d.name}_m": "f8" for d in package.drives})
    out.update({f"spring_{d.name}_n": "f8" for d in package.drives})
    # per DOF the scenario's input force on the floater (rthmt_mj/rig/excitation.py; 0: none)
    out.update({f"input_force_{a}_n": "f8" for a in axes})
    return out


def channels_of(package) -> dict:
    """The layout a run of ``package`` records: ``CHANNELS`` for one coupled DOF."""
    return CHANNELS if len(package.coupled) == 1 else dof_channels(package)


def axis_drives(package, axis: int) -> tuple:
    """Indices (in [[drives]]) of the mooring and the environmental drive along ``axis``
    (None where the rig has none; the first of a role: a cable pair's -axis winch, which
    carries the pair's net pull)."""
    role = {d.role: i for i, d in reversed(list(enumerate(package.drives))) if d.axis == axis}
    return role.get("mooring"), role.get("environmental")


def one_dof_row(run):
    """``row(out, inp, new, delay_ms, tracker_x, tripped)`` of the 1-DOF layout for the built
    run ``run`` (rthmt_mj.loop.hybrid.HybridRun)."""
    s, rig = run.s, run.rig
    mdl = rig.model
    d = mdl.data
    bit = s.drive.position_bit_m
    # the force on the floater along the first coupled axis from every drive's spring on it,
    # by its side and role (rthmt_mj/rig/springs.py)
    axis = axis_force(run.package, rig.model.springs, run.package.coupled[0].axis)
    rings = tuple(dr.signals.get("ring") for dr in run.package.drives)
    q_drive = tuple(mdl.q_drive)
    env_i = tuple(i for i, _, k in axis.terms if k)
    q_c, q_l, q_r = mdl.q_carriage, mdl.q_left, mdl.q_right
    # the mooring (left) and environmental (right) drive of the surge, by the package's
    # signal names; a rig without one records zeros for it
    has_l, has_r = q_l is not None, q_r is not None
    i_l, i_r = mdl.i_left, mdl.i_right
    sig_l = run.package.drives[i_l].signals if has_l else {}
    sig_r = run.package.drives[i_r].signals if has_r else {}
    tgt_l, tgt_r = sig_l.get("target"), sig_r.get("target")
    st_l, st_r = sig_l.get("status_word"), sig_r.get("status_word")
    ring_l, ring_r = sig_l.get("ring"), sig_r.get("ring")
    dof_c = mdl.dof_carriage
    q_h, q_p = mdl.q_heave, mdl.q_pitch
    hydro = mdl.hydro
    zero_m = rig.carriage_zero_m
    coupling = run.coupling
    sym_surge, sym_cmd, sym_full = run.sym_surge, run.sym_cmd, run.sym_surge_full
    # the environmental drive's zero: the PLC's (link.env_drive_zero), or where it stood at
    # startRTHMT (as the N-DOF layout)
    sym_env0 = run.sym_env0
    def zeros():
        """The drives' positions at startRTHMT (the PLC's zero of the environmental drive
        where it keeps one), None before."""
        if sym_env0 is not None:
            z = [0.0] * len(q_drive)
            for i in env_i:
                z[i] = sym_env0.get()
            return z
        return run.env_zero_m or None

    def row(out, inp, new, delay_ms, tracker_x, tripped):
        qp = d.qpos.tolist()
        tension = rig.spring_tensions_n
        tl = tension[i_l] if has_l else 0.0
        tr = tension[i_r] if has_r else 0.0
        x_l = qp[q_l] if has_l else 0.0
        x_r = qp[q_r] if has_r else 0.0
        rl = inp[ring_l] if ring_l else 0.0
        rr = inp[ring_r] if ring_r else 0.0
        xs = [qp[q] for q in q_drive]
        z = zeros()
        achieved = axis.of(tension, xs, z)
        ring_moor = axis.of([inp[r] if r else 0.0 for r in rings], xs, z)
        return (d.time, sym_surge.get(), qp[q_c], float(d.qvel[dof_c]), x_l, x_r,
                out[tgt_l] * bit if has_l else 0.0, out[tgt_r] * bit if has_r else 0.0,
                sym_cmd.get(), achieved, tl, tr, rl,
                rr, ring_moor, coupling.last[0], sym_full.get(),
                new, delay_ms, tripped, inp[st_l] if has_l else 0, inp[st_r] if has_r else 0,
                rig.stiction.bound_n, qp[q_h] if q_h is not None else 0.0,
                qp[q_p] if q_p is not None else 0.0,
                hydro.last_loads[0] if hydro is not None else 0.0, tracker_x,
                qp[q_c] - zero_m)
    return row


def one_dof_scene(rig):
    """``scene()``: the three wagons' positions (mooring drive, carriage, environmental
    drive; rthmt_mj/rigs/dry/model/rig.xml's bodies from their home) and the two spring tensions, for the
    observer's 3D scene of the 1-DOF rigs."""
    mdl = rig.model
    qpos = mdl.data.qpos
    home = [float(mdl.model.body_pos[b, 0]) for b in mdl.drawn_bodies()]
    q_c, q_l, q_r, i_l, i_r = mdl.q_carriage, mdl.q_left, mdl.q_right, mdl.i_left, mdl.i_right

    def scene():
        tension = rig.spring_tensions_n
        x_l = float(qpos[q_l]) if q_l is not None else 0.0
        x_r = float(qpos[q_r]) if q_r is not None else 0.0
        return ((home[0] + x_l, home[1] + float(qpos[q_c]), home[2] + x_r),
                (tension[i_l] if i_l is not None else 0.0,
                 tension[i_r] if i_r is not None else 0.0))
    return scene


def dof_row(run):
    """``row(out, inp, new, delay_ms, tracker_x, tripped)`` of the N-DOF layout: per DOF its
    mooring and environmental drive along its axis; the environmental drives' travel from
    where they stood at startRTHMT (``run.env_zero_m``, zero before)."""
    rig, pkg = run.rig, run.package
    coupling = run.coupling
    positions = tuple(run.plc.symbol(c.link["position"]) for c in pkg.coupled)
    commands = tuple(run.plc.symbol(c.link["command"]) for c in pkg.coupled)
    # per DOF the force of its springs on the floater by side and role (rig/springs.py)
    axes = tuple(axis_force(pkg, rig.model.springs, c.axis) for c in pkg.coupled)
    ring_keys = tuple(d.signals.get("ring") for d in pkg.drives)
    targets = tuple(d.signals["target"] for d in pkg.drives)
    bit = run.s.drive.position_bit_m

    def row(out, inp, new, delay_ms, tracker_x, tripped):
        drives = rig.drive_positions_m()
        tension = rig.spring_tensions_n
        e = run.env_zero_m or None
        ring_n = [inp[r] if r else 0.0 for r in ring_keys]
        achieved = [a.of(tension, drives, e) for a in axes]
        rings = [a.of(ring_n, drives, e) for a in axes]
        return (rig.time_s, *[p.get() for p in positions], *[c.get() for c in commands],
                *achieved, *coupling.last, *drives, new, tripped, *rings, *rig.position_m(),
                *[out[k] * bit for k in targets], *tension, *run.input_force_n)
    return row
