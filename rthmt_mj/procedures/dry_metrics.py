"""Pure functions that turn recorded series into the thesis' measures. Inputs are 1-D arrays at
the PLC cycle; units in the names."""
from __future__ import annotations

import numpy as np


def turning_points(t_s: np.ndarray, x_m: np.ndarray, eps_m: float = 2e-6):
    """Times and positions where the motion reverses. Samples that move less than ``eps_m``
    (standstill, encoder resolution) belong to no direction; the final standstill is no
    turning point."""
    dx = np.diff(x_m)
    moving = np.flatnonzero(np.abs(dx) > eps_m)
    if moving.size == 0:
        return np.array([]), np.array([])
    signs = np.sign(dx[moving])
    change = np.flatnonzero(signs[1:] != signs[:-1])
    times, values = [], []
    for c in change:
        a, b = moving[c], moving[c + 1] + 1
        segment = x_m[a:b + 1]
        k = int(np.argmax(segment) if signs[c] > 0 else np.argmin(segment))
        times.append(t_s[a + k])
        values.append(x_m[a + k])
    return np.array(times), np.array(values)


def decay_metrics(t_s: np.ndarray, x_m: np.ndarray, release_time_s: float,
                  rest_velocity_m_per_s: float, dt_s: float) -> dict:
    """Decay test [8.1]: natural period, successive extremes relative to the final rest
    position, the rest position and the number of periods from release to rest."""
    keep = t_s > release_time_s + 1e-9  # the row at release_time_s was taken before it
    t, x = t_s[keep], x_m[keep]
    rest = float(x[-1])
    v = np.gradient(x, dt_s)
    moving = np.flatnonzero(np.abs(v) > rest_velocity_m_per_s)
    t_rest = float(t[moving[-1]]) if moving.size else float(t[0])
    tt, xx = turning_points(t, x)
    # the release point is the first extreme
    times = np.concatenate([[t[0]], tt])
    extremes = np.concatenate([[x[0]], xx]) - rest
    half_periods = np.diff(times)
    period = float(2.0 * np.mean(half_periods)) if half_periods.size else float("nan")
    at_rest = bool(t_rest < t[-1] - 0.5)
    # Periods counted as the thesis counts them [8.1]: swings from release to the final
    # stop, two to a period.
    swings = len(extremes) if at_rest else float("nan")
    return {
        "natural_period_s": period,
        "extremes_m": [float(e) for e in extremes],
        "rest_position_m": rest,
        "periods_to_rest": swings / 2.0,
        "time_to_rest_s": t_rest - float(t[0]),
    }


def coulomb_decay(amplitude_m: float, mass_kg: float, stiffness_n_per_m: float,
                  kinetic_n: float, static_n: float) -> dict:
    """Analytic Coulomb-damped oscillator released from rest at ``amplitude_m`` from its
    spring equilibrium: each half period shortens the amplitude by 2F/k; motion ends at the
    first turning point where the spring cannot overcome friction (|k a| <= max(Fs, Fk))."""
    omega = np.sqrt(stiffness_n_per_m / mass_kg)
    delta = 2.0 * kinetic_n / stiffness_n_per_m
    hold = max(static_n, kinetic_n) / stiffness_n_per_m
    extremes = [amplitude_m]
    a = amplitude_m
    while abs(a) > hold:
        a = -np.sign(a) * (abs(a) - delta)
        extremes.append(float(a))
    return {"natural_period_s": float(2 * np.pi / omega), "extremes_from_equilibrium_m": extremes,
            "decrement_per_period_m": 2 * delta}


def lag_ms(setpoint: np.ndarray, actual: np.ndarray, dt_s: float, max_lag_s: float = 0.2) -> float:
    """Delay of ``actual`` behind ``setpoint``, two-sided: positive where ``actual`` lags,
    negative where it leads. The peak of their normalized cross-correlation over lags from
    -``max_lag_s`` to +``max_lag_s``, the set point's window fixed (its samples from
    ``max_lag_s`` to ``max_lag_s`` before its end, so every lag compares as many samples),
    refined by a parabola through the three samples around the peak. A peak on the search
    window's edge is no peak (the delay lies outside the window, or the signals are not a
    shifted copy of each other): NaN, never the edge's value."""
    n_lag = int(round(max_lag_s / dt_s))
    m = len(setpoint) - 2 * n_lag
    if m < 10:
        raise ValueError("series too short for the lag window")
    a = setpoint[n_lag:n_lag + m] - setpoint[n_lag:n_lag + m].mean()
    na = np.linalg.norm(a)
    cc = np.empty(2 * n_lag + 1)
    for i in range(2 * n_lag + 1):
        b = actual[i:i + m] - actual[i:i + m].mean()
        nb = np.linalg.norm(b)
        cc[i] = np.dot(a, b) / (na * nb) if na > 0 and nb > 0 else 0.0
    k = int(np.argmax(cc))
    if k == 0 or k == 2 * n_lag:
        return float("nan")
    y0, y1, y2 = cc[k - 1], cc[k], cc[k + 1]
    denom = y0 - 2 * y1 + y2
    shift = 0.5 * (y0 - y2) / denom if denom != 0 else 0.0
    return float((k - n_lag + shift) * dt_s * 1e3)


def rise_time_90_ms(t_s: np.ndarray, actual_m: np.ndarray, step_time_s: float,
                    start_m: float, step_m: float) -> float:
    """Time from the step command until the actual position first covers 90 % of the step."""
    after = t_s >= step_time_s
    progress = (actual_m[after] - start_m) / step_m
    hit = np.flatnonzero(progress >= 0.9)
    if hit.size == 0:
        return float("nan")
    return float((t_s[after][hit[0]] - step_time_s) * 1e3)
