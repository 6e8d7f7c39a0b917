"""A small linear model of the force concept's loop (issue 18, rig.actuation = "force"): why
it rings at the load link's resonance on the hull, and which force-loop gains keep it stable
on a given floater.

The loop, per 1 ms PLC cycle k, in the order the twin runs it (rthmt_mj/procedures/qualification.py,
rthmt_mj/rig/concepts.py ForceRig):

* the load cell reads the link's tension ``y_k = k_link (x_floater - x_forcer)`` (its
  spring part; rig/rig.py), through its low-pass (the ForceRing's Bessel filter discretized
  with a zero-order hold at the cycle, rig/sensors.py: strictly proper, so it holds one cycle
  of delay besides its own lag);
* FB_ForceLoop (MooringForce.st): ``e = set - cell``, ``u = set + Kp e + I + Ki e dt``,
  ``I += Ki e dt``; the forcer's force set point is ``-u``;
* the drive's current loop (rig/actuation.py ForceDrive): ``F_k = F_(k-1) + a (-u_k -
  F_(k-1))``, ``a = 1 - exp(-2 pi f_c dt)``, held over the coming cycle;
* the mechanics over the cycle, exact for a held force (zero-order hold): the forcer (mass
  ``m_f``) and the floater (``m_c``) joined by the link (``k_link``, ``c_link``), the floater
  held to the ground by ``k_g``, ``c_g`` (the qualification tests' grip; in an RTHMT run the
  environmental spring, ~0) and the water's damping in surge (tiny at tens of hertz).

Left out, on purpose: the forcer's rail friction (Coulomb, 5 N: it is no damping while the
forcer slides one way, so the model is the sliding forcer; while it sticks it clamps the
mode, which is why a slow or small motion does not ring), the integral's anti-windup and
the set point's path (the environmental ring, 20 Hz, feeds the set point, not the loop), the
hull's heave and pitch (the link on the deck hook), and MuJoCo's implicit integration of the
link's damping. The model's parameters are the scenario's keys (``plant_of``).

A closed loop is stable when every eigenvalue of its one-cycle map lies inside the unit
circle; the least-damped eigenvalue's angle is the ringing frequency. ``critical_ki`` bisects
Ki for the boundary; ``tuned_gains`` is the design rule of docs/explanation/actuation.md.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np


@dataclass(frozen=True)
class ForceLoopPlant:
    forcer_mass_kg: float
    link_stiffness_n_per_m: float
    link_damping_n_s_per_m: float
    floater_mass_kg: float
    floater_stiffness_n_per_m: float  # the floater to the ground (grip, springs, water)
    floater_damping_n_s_per_m: float
    current_loop_bandwidth_hz: float
    loadcell_cutoff_hz: float
    cycle_s: float = 0.001
    loadcell_order: int = 4
    loadcell_filter: bool = True  # False: the cell read straight (a wrong model, for tests)


def plant_of(s, held: bool = True) -> ForceLoopPlant:
    """The plant of a scenario ``s`` with the force concept: its drive wagon, load link,
    current loop, load cell and floater; ``held``: the floater in the qualification tests'
    grip (else held only by the two 60.9 N/m springs)."""
    a, r, q = s.actuation, s.rig, s.qualification
    k_g = q.hold_stiffness_n_per_m if held else 2.0 * r.spring_stiffness_n_per_m
    c_g = q.hold_damping_n_s_per_m if held else 0.0
    return ForceLoopPlant(
        forcer_mass_kg=r.drive_wagon_mass_kg, link_stiffness_n_per_m=a.link_stiffness_n_per_m,
        link_damping_n_s_per_m=a.link_damping_n_s_per_m, floater_mass_kg=r.carriage_mass_kg,
        floater_stiffness_n_per_m=k_g, floater_damping_n_s_per_m=c_g,
        current_loop_bandwidth_hz=a.current_loop_bandwidth_hz,
        loadcell_cutoff_hz=a.loadcell_cutoff_hz, cycle_s=s.cycle_s)


def _mechanics(p: ForceLoopPlant) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(Ad, Bd, C): states forcer x, v, floater x, v; input the forcer's force (+x, held over
    the cycle); output the link's tension (its spring part, as the cell reads it)."""
    from scipy.linalg import expm

    mf, mc = p.forcer_mass_kg, p.floater_mass_kg
    k, c = p.link_stiffness_n_per_m, p.link_damping_n_s_per_m
    kg, cg = p.floater_stiffness_n_per_m, p.floater_damping_n_s_per_m
    a = np.array([[0.0, 1.0, 0.0, 0.0],
                  [-k / mf, -c / mf, k / mf, c / mf],
                  [0.0, 0.0, 0.0, 1.0],
                  [k / mc, c / mc, -(k + kg) / mc, -(c + cg) / mc]])
    b = np.array([[0.0], [1.0 / mf], [0.0], [0.0]])
    n = 4
    big = np.zeros((n + 1, n + 1))
    big[:n, :n], big[:n, n:] = a, b
    e = expm(big * p.cycle_s)
    return e[:n, :n], e[:n, n:], np.array([[-k, 0.0, k, 0.0]])


def _cell(p: ForceLoopPlant) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The load cell's filter as a discrete state space (the twin's own design)."""
    if not p.loadcell_filter:
        return np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), np.ones((1, 1))
    from scipy import signal

    from ..rig.sensors import design_sos

    sos = np.array(design_sos(p.loadcell_order, p.loadcell_cutoff_hz, p.cycle_s))
    af, bf, cf, df = signal.tf2ss(*signal.sos2tf(sos))
    return af, bf, cf, df


def loop_matrix(p: ForceLoopPlant, kp: float, ki_per_s: float) -> np.ndarray:
    """The closed loop's one-cycle map z_(k+1) = M z_k, z = (mechanics 4, cell filter,
    the integral, the held motor force), set point zero (it does not change stability)."""
    ad, bd, cm = _mechanics(p)
    af, bf, cf, df = _cell(p)
    dt = p.cycle_s
    al = 1.0 - math.exp(-2.0 * math.pi * p.current_loop_bandwidth_hz * dt)
    nf = af.shape[0]
    n = 4 + nf + 2
    ix, jf, ji, jF = slice(0, 4), slice(4, 4 + nf), 4 + nf, 5 + nf
    # the cell's output w_k = cf s_k + df C x_k; e = -w
    w = np.zeros((1, n))
    w[:, ix] = df @ cm
    w[:, jf] = cf
    e = -w
    u = (kp + ki_per_s * dt) * e
    u[0, ji] += 1.0
    force = -al * u  # F_k = (1 - a) F_(k-1) + a (-u_k)
    force[0, jF] += 1.0 - al
    m = np.zeros((n, n))
    m[ix, :] = bd @ force
    m[ix, ix] += ad
    if nf:
        m[jf, ix] = bf @ cm
        m[jf, jf] = af
    m[ji, :] = ki_per_s * dt * e
    m[ji, ji] += 1.0
    m[jF, :] = force
    return m


def least_damped(p: ForceLoopPlant, kp: float, ki_per_s: float) -> tuple[float, float]:
    """(|z|, frequency in Hz) of the closed loop's eigenvalue nearest the unit circle, among
    those that oscillate (the integral's real pole near 1 is left out)."""
    z = np.linalg.eigvals(loop_matrix(p, kp, ki_per_s))
    osc = z[np.abs(np.angle(z)) > 2 * math.pi * 1.0 * p.cycle_s]  # above 1 Hz
    i = int(np.argmax(np.abs(osc)))
    return float(abs(osc[i])), float(abs(np.angle(osc[i])) / (2 * math.pi * p.cycle_s))


def stable(p: ForceLoopPlant, kp: float, ki_per_s: float) -> bool:
    """The loop's oscillating modes (the link's resonance) decay. The modes below 1 Hz are
    left out: the integral's, and with a free floater the forcer's drift, neutral in torque
    mode (nothing holds the forcer's position; its eigenvalue sits on 1)."""
    return least_damped(p, kp, ki_per_s)[0] < 1.0


def critical_ki(p: ForceLoopPlant, kp: float = 0.0, ki_max: float = 1e4,
                tol: float = 1e-3) -> float | None:
    """The least Ki (1/s) at which the loop goes unstable with ``kp``; None if it is stable
    up to ``ki_max`` (or already unstable at Ki -> 0)."""
    lo, hi = 1e-2, ki_max
    if not stable(p, kp, lo) or stable(p, kp, hi):
        return None
    while hi - lo > tol * lo:
        mid = math.sqrt(lo * hi)
        lo, hi = (mid, hi) if stable(p, kp, mid) else (lo, mid)
    return 0.5 * (lo + hi)


def frequency_response(p: ForceLoopPlant, kp: float, ki_per_s: float,
                       f_hz: np.ndarray) -> np.ndarray:
    """The loop's open-loop gain L(e^(j w dt)) broken at the cell's reading (the loop closes
    with -1): controller, current loop, mechanics, cell."""
    ad, bd, cm = _mechanics(p)
    af, bf, cf, df = _cell(p)
    dt = p.cycle_s
    al = 1.0 - math.exp(-2.0 * math.pi * p.current_loop_bandwidth_hz * dt)
    out = []
    for f in np.atleast_1d(f_hz):
        z = np.exp(2j * math.pi * f * dt)
        pi = kp + ki_per_s * dt * z / (z - 1.0)  # u = (Kp + Ki dt z/(z-1)) e
        cur = al * z / (z - (1.0 - al))  # F_k from -u_k
        # the force held over cycle k reaches the output at k+1: x_(k+1) = Ad x_k + Bd F_k
        mech = (cm @ np.linalg.solve(z * np.eye(4) - ad, bd))[0, 0]
        cell = df[0, 0] + ((cf @ np.linalg.solve(z * np.eye(af.shape[0]) - af, bf))[0, 0]
                           if af.shape[0] else 0.0)
        # y = mech F, F = -cur u, u = pi e, e = -cell y: y = (pi cur mech cell) y, the
        # loop gain L (closed as 1 + L) is minus that (mech is -1 at low frequency)
        out.append(-pi * cur * mech * cell)
    return np.array(out)


def gain_margin_db(p: ForceLoopPlant, kp: float, ki_per_s: float) -> float:
    """The gain margin (dB) at the phase crossover nearest the link's resonance: by how much
    the gains could grow before the loop rings."""
    f = np.geomspace(1.0, 0.5 / p.cycle_s, 4000)
    lg = frequency_response(p, kp, ki_per_s, f)
    ph = np.unwrap(np.angle(lg))
    cross = np.flatnonzero(np.diff(np.sign(np.sin(ph))) != 0)
    best = math.inf
    for i in cross:
        if math.cos(ph[i]) < 0:  # a -180 deg crossing
            best = min(best, -20.0 * math.log10(abs(lg[i])))
    return best


def tuned_gains(p: ForceLoopPlant, gain_margin: float = 6.0, kp: float = 0.0,
                ki_limit_per_s: float | None = None) -> float:
    """The design rule (docs/explanation/actuation.md): the Ki (1/s, with ``kp``) that leaves the loop a
    gain margin of ``gain_margin`` dB at its link resonance, i.e. the critical Ki divided by
    10^(margin/20) (the loop's gain is proportional to Ki where Kp is 0); at most
    ``ki_limit_per_s`` (the dry rig's calibrated gain: more Ki than the load tracking test
    asked buys nothing there)."""
    crit = critical_ki(replace(p), kp)
    ki = math.inf if crit is None else crit / 10.0 ** (gain_margin / 20.0)
    if ki_limit_per_s is not None:
        ki = min(ki, ki_limit_per_s)
    return ki
