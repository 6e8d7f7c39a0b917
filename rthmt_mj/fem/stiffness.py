"""Dynamic stiffness K(iw) of a mooring deck: forced harmonic motion of the coupled points.

All coupled points move together along one axis, x(t) = A r(t) sin(w t), with a smooth ramp
r(t) = (1 - cos(pi t / T_r)) / 2 over ``ramp_periods`` periods (at least 3), then
``settle_periods`` periods at full amplitude, then ``measure_periods`` whole periods (at least 3)
over which the summed line force on the coupled points along the axis is projected on sin and
cos. With F(t) ~ F0 + a sin(w t) + b cos(w t) and

    F(t) = -(k_real x(t) + (k_imag / w) x'(t))    (first harmonic)

k_real = -a / A and k_imag = -b / A: a static restoring stiffness is a positive k_real, line
damping a positive k_imag. Full scale, SI. The same harmonic analysis is used on MoorDyn's
force history (``rthmt_mj.fem.moordyn_ref``), so both models are judged by one yardstick.

Sampling: each FEM step ends exactly on the prescribed path (position and velocity at the end
of the step are the analytic ones; see ``path_step``), so the phase carries no half-step bias.
"""
from __future__ import annotations

import math

import numpy as np

from ..errors import RthmtError
from .system import Integration, MooringSystem

AXES = {"x": 0, "y": 1, "z": 2}
# FEM step [assumption: T/200 with the exact end-of-step path. Measured on the 2-line deck: at
# T = 1 s, T/200 and T/400 differ by 0.3 % in |K| and 0.08 deg; at T = 100 s, dt = 0.05 and 0.5 s
# by 0.001 % and 0.01 deg]; capped at 0.5 s
STEPS_PER_PERIOD = 200
MAX_DT_S = 0.5
# Newton's velocity error bound [measured: with the default position tolerance alone (1e-5 m)
# the velocity error gamma/(beta dt) 1e-5 is 4e-3 m/s at T = 1 s (dt 5 ms), inside the seabed
# friction's creep branch (v0 = 0.01 m/s), and |K| at T = 1 s, A = 0.1 m comes out 7 % below
# MoorDyn's; with 1e-4 m/s it is within 0.2 %]
VELOCITY_TOLERANCE_M_PER_S = 1e-4


def ramped_sine(t: float, amplitude_m: float, omega: float, ramp_s: float) -> tuple[float, float]:
    """x = A r(t) sin(w t) with r = (1 - cos(pi t / ramp)) / 2 up to ``ramp_s``; (x, dx/dt)."""
    s, c = math.sin(omega * t), math.cos(omega * t)
    if ramp_s > 0 and t < ramp_s:
        r = 0.5 * (1.0 - math.cos(math.pi * t / ramp_s))
        dr = 0.5 * math.pi / ramp_s * math.sin(math.pi * t / ramp_s)
    else:
        r, dr = 1.0, 0.0
    return amplitude_m * r * s, amplitude_m * (dr * s + r * omega * c)


def path_step(t_end: float, dt: float, amplitude_m: float, omega: float, ramp_s: float
              ) -> tuple[float, float]:
    """(start position, velocity) for a step ending at ``t_end``: the MoorDyn/our convention
    moves the coupled points from x at constant v over dt, so x = x(t_end) - v dt with
    v = x'(t_end) ends the step exactly on the path."""
    x, v = ramped_sine(t_end, amplitude_m, omega, ramp_s)
    return x - v * dt, v


def first_harmonic(t: np.ndarray, force: np.ndarray, omega: float, amplitude_m: float
                   ) -> tuple[float, float]:
    """(k_real, k_imag) from samples over whole periods (uniform step, the last period's end
    excluded): least squares of F = F0 + a sin + b cos."""
    basis = np.column_stack([np.ones_like(t), np.sin(omega * t), np.cos(omega * t)])
    coef, *_ = np.linalg.lstsq(basis, force, rcond=None)
    return -float(coef[1]) / amplitude_m, -float(coef[2]) / amplitude_m


def schedule(period_s: float, dt_s: float | None, ramp_periods: int, settle_periods: int,
             measure_periods: int) -> tuple[float, int, int]:
    """(dt, steps before the measurement window, steps in it): dt divides the period."""
    if ramp_periods < 3 or measure_periods < 3:
        raise RthmtError("dynamic stiffness needs a ramp of >= 3 periods and >= 3 measured periods")
    target = dt_s if dt_s else min(period_s / STEPS_PER_PERIOD, MAX_DT_S)
    per = max(int(math.ceil(period_s / target - 1e-9)), 8)
    dt = period_s / per
    return dt, per * (ramp_periods + settle_periods), per * measure_periods


def _check(periods_s, amplitude_m: float, axis: str) -> None:
    if axis not in AXES:
        raise RthmtError(f"--axis: '{axis}' is not x, y or z")
    if not periods_s:
        raise RthmtError("--periods: give at least one period")
    for p in periods_s:
        if not (math.isfinite(p) and 0.05 <= p <= 1000.0):
            raise RthmtError(f"--periods: {p} s is outside 0.05..1000 s")
    if not (math.isfinite(amplitude_m) and 0 < amplitude_m <= 100.0):
        raise RthmtError(f"--amplitude: {amplitude_m} m is outside (0, 100] m")


def dynamic_stiffness(deck_path, periods_s, amplitude_m: float, axis: str = "x",
                      elements_per_line: int | None = None, segments_scale: float | None = None,
                      ramp_periods: int = 3, settle_periods: int = 1, measure_periods: int = 3,
                      dt_s: float | None = None, friction: bool = True,
                      system: MooringSystem | None = None,
                      velocity_tolerance_m_per_s: float = VELOCITY_TOLERANCE_M_PER_S,
                      offset_m=None, hydro_directions: str = "element") -> dict:
    """K(iw) = k_real + i k_imag of the deck's coupled points moved together along ``axis``
    (full scale, N/m), one entry per period in ``periods_s``. Each period starts from the
    static equilibrium. ``dt_s`` None: T/200, at most 0.5 s. Newton is converged on the
    velocity too (``velocity_tolerance_m_per_s``, see VELOCITY_TOLERANCE_M_PER_S); a given
    ``system`` keeps its own integration settings. ``offset_m``: (dx, dy[, dz]) the coupled
    points stand at, off the deck's (e.g. the lines' horizontal equilibrium,
    rthmt_mj.fem.analysis.horizontal_equilibrium, where the 2-DOF rig's FEM starts); default
    none. ``cross``: the same harmonic analysis of the force along each axis (x, y, z) for the
    motion along ``axis``: the column of the stiffness matrix, K_ij = -dF_i / dx_j.
    ``hydro_directions``: the drag and added-mass direction convention of a system built here
    (rthmt_mj.fem.model.hydro_direction_ends)."""
    periods = [float(p) for p in periods_s]
    _check(periods, float(amplitude_m), axis)
    k = AXES[axis]
    if system is None:
        mesh = {}
        if elements_per_line:
            mesh["elements_per_line"] = int(elements_per_line)
        if segments_scale:
            mesh["segments_scale"] = float(segments_scale)
        system = MooringSystem.from_moordyn(
            str(deck_path), friction=friction, hydro_directions=hydro_directions, **mesh,
            integration=Integration(velocity_tolerance_m_per_s=velocity_tolerance_m_per_s,
                                    max_iterations=60))
    ms = system
    x0 = ms.coupled_x0.reshape(-1, 3).copy()
    if offset_m is not None:
        x0[:, :len(offset_m)] += np.asarray(offset_m, float)
    ms.initialize(x0.ravel())
    equilibrium = (ms.X.copy(), ms.T.copy(), ms.F.copy())
    k_real, k_imag, dts = [], [], []
    cross = {a: ([], []) for a in AXES}
    for period in periods:
        omega = 2 * math.pi / period
        dt, n_before, n_measure = schedule(period, dt_s, ramp_periods, settle_periods,
                                           measure_periods)
        ramp_s = ramp_periods * period
        ms.X, ms.T, ms.F = (a.copy() for a in equilibrium)
        ms.V[:] = 0.0
        ms.A[:] = 0.0
        t_keep = np.empty(n_measure)
        f_keep = np.empty((n_measure, 3))
        for i in range(n_before + n_measure):
            t = i * dt
            s, v = path_step(t + dt, dt, amplitude_m, omega, ramp_s)
            x = x0.copy()
            x[:, k] += s
            vel = np.zeros_like(x0)
            vel[:, k] = v
            f = ms.step(x.ravel(), vel.ravel(), t, dt).reshape(-1, 3)
            j = i - n_before
            if j >= 0:
                t_keep[j] = t + dt
                f_keep[j] = f.sum(axis=0)
        for a, i in AXES.items():
            kr, ki = first_harmonic(t_keep, f_keep[:, i], omega, amplitude_m)
            cross[a][0].append(kr)
            cross[a][1].append(ki)
        k_real.append(cross[axis][0][-1])
        k_imag.append(cross[axis][1][-1])
        dts.append(dt)
    ms.X, ms.T, ms.F = (a.copy() for a in equilibrium)
    ms.V[:] = 0.0
    ms.A[:] = 0.0
    return {"period_s": periods, "amplitude_m": float(amplitude_m), "axis": axis,
            "k_real_N_per_m": k_real, "k_imag_N_per_m": k_imag,
            "cross": {a: {"k_real_N_per_m": kr, "k_imag_N_per_m": ki}
                      for a, (kr, ki) in cross.items()},
            "dt_s": dts, "elements": int(len(ms.mesh.L0)),
            "ramp_periods": ramp_periods, "settle_periods": settle_periods,
            "measure_periods": measure_periods}


def magnitude_phase(k_real, k_imag) -> tuple[np.ndarray, np.ndarray]:
    """|K| (N/m) and its phase (deg) from the k_real, k_imag lists."""
    kr, ki = np.asarray(k_real, float), np.asarray(k_imag, float)
    return np.hypot(kr, ki), np.degrees(np.arctan2(ki, kr))
