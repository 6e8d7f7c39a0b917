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
from .system import MooringSystem

AXES = {"x": 0, "y": 1, "z": 2}
# FEM step [assumption: T/200 resolves the first harmonic to far better than 1 deg of phase
# with the exact end-of-step path; capped at 0.05 s, the FEM's default step, for long periods]
STEPS_PER_PERIOD = 200
MAX_DT_S = 0.05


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
                      system: MooringSystem | None = None) -> dict:
    """K(iw) = k_real + i k_imag of the deck's coupled points moved together along ``axis``
    (full scale, N/m), one entry per period in ``periods_s``. Each period starts from the
    static equilibrium. ``dt_s`` None: T/200, at most 0.05 s."""
    periods = [float(p) for p in periods_s]
    _check(periods, float(amplitude_m), axis)
    k = AXES[axis]
    if system is None:
        mesh = {}
        if elements_per_line:
            mesh["elements_per_line"] = int(elements_per_line)
        if segments_scale:
            mesh["segments_scale"] = float(segments_scale)
        system = MooringSystem.from_moordyn(str(deck_path), friction=friction, **mesh)
    ms = system
    ms.initialize()
    x0 = ms.coupled_x0.reshape(-1, 3).copy()
    equilibrium = (ms.X.copy(), ms.T.copy(), ms.F.copy())
    k_real, k_imag, dts = [], [], []
    for period in periods:
        omega = 2 * math.pi / period
        dt, n_before, n_measure = schedule(period, dt_s, ramp_periods, settle_periods,
                                           measure_periods)
        ramp_s = ramp_periods * period
        ms.X, ms.T, ms.F = (a.copy() for a in equilibrium)
        ms.V[:] = 0.0
        ms.A[:] = 0.0
        t_keep = np.empty(n_measure)
        f_keep = np.empty(n_measure)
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
                f_keep[j] = f[:, k].sum()
        kr, ki = first_harmonic(t_keep, f_keep, omega, amplitude_m)
        k_real.append(kr)
        k_imag.append(ki)
        dts.append(dt)
    ms.X, ms.T, ms.F = (a.copy() for a in equilibrium)
    ms.V[:] = 0.0
    ms.A[:] = 0.0
    return {"period_s": periods, "amplitude_m": float(amplitude_m), "axis": axis,
            "k_real_N_per_m": k_real, "k_imag_N_per_m": k_imag,
            "dt_s": dts, "elements": int(len(ms.mesh.L0)),
            "ramp_periods": ramp_periods, "settle_periods": settle_periods,
            "measure_periods": measure_periods}


def magnitude_phase(k_real, k_imag) -> tuple[np.ndarray, np.ndarray]:
    """|K| (N/m) and its phase (deg) from the k_real, k_imag lists."""
    kr, ki = np.asarray(k_real, float), np.asarray(k_imag, float)
    return np.hypot(kr, ki), np.degrees(np.arctan2(ki, kr))
