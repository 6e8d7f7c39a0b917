"""A linearized delay model of the RTHMT loop, and its stability boundary.

Derivation (model scale, small motions about rest, friction left out):
* carriage: m x'' = F, F the springs' force on it;
* the PLC and mooring drive: every cycle the set point moves by (F_cmd - F) / S (S =
  springstiff = 95.8 N/m, SurgeForce) and the drive follows its set point with the position
  gain Kv, so F' = a (F_cmd - F) - k_s x' with a = k1 Kv / S; k_s = k1 + k2 is the springs'
  direct stiffness, felt before the drive can react (the stiff springs of 8.1.2);
* the FEM: F_cmd(t) = -[K(D) x](t - tau): the lines' dynamic stiffness K(i w) = k(w) + i w c(w)
  (restoring, line inertia and drag, axial damping), seen after the link delay tau (latency,
  half a FEM sub-step of hold, one PLC cycle).
Laplace: m s^2 + k_s s / (s + a) + a K(s) e^{-s tau} / (s + a) = 0. A root crosses the
imaginary axis at s = i w where Z(w) = k_s i w / (i w + a) + a K(i w) e^{-i w tau} / (i w + a)
is real, and then m = Re Z / w^2: below that critical mass the loop is unstable. The delayed
damping term is what flips: a force that lags the velocity by more than a quarter period feeds
energy into a light carriage (for m x'' + c x'(t - tau) = 0 the boundary is c tau / m = pi / 2).
K(i w) is measured on the FEM itself by small forced oscillations (identify_fem).
"""
from __future__ import annotations

import math

import numpy as np

from ..fem.system import MooringSystem, translate
from ..scaling import for_scenario
from .hybrid import deck_path

DEFAULT_FREQS_HZ = (0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 5.0, 6.0, 7.0, 8.0, 10.0, 12.0)


def dynamic_stiffness(s, f_model_hz: float, amplitude_full_m: float = 0.1) -> complex:
    """K(i w) at model scale (N/m): -F / x for a small surge sine of all fairleads."""
    ms = MooringSystem.from_moordyn(deck_path(s), elements_per_line=s.fem.elements_per_line or None,
                                    friction=s.fem.seabed_friction)
    ms.initialize()
    SCALES = for_scenario(s)
    x0 = ms.coupled_x0.reshape(-1, 3)
    f_full = f_model_hz / SCALES.time
    w = 2 * math.pi * f_full
    period = 1 / f_full
    dt = min(period / 40, SCALES.time_to_full(s.link.step_s / s.link.substeps))
    n = int(round(6 * period / dt))
    ts, fs = [], []
    for i in range(n):
        t = i * dt
        x, v = translate(x0, amplitude_full_m * math.sin(w * t), amplitude_full_m * w * math.cos(w * t), 0)
        force = ms.step(x.ravel(), v.ravel(), t, dt).reshape(-1, 3)
        ts.append(t + dt)
        fs.append(force[:, 0].sum())
    ts, fs = np.array(ts), np.array(fs)
    keep = ts > 3 * period
    basis = np.column_stack([np.sin(w * ts[keep]), np.cos(w * ts[keep]), np.ones(keep.sum())])
    a_sin, b_cos, _ = np.linalg.lstsq(basis, fs[keep], rcond=None)[0]
    k_full = -a_sin / amplitude_full_m
    c_full = -b_cos / (amplitude_full_m * w)
    return complex(SCALES.stiffness_to_model(k_full), 2 * math.pi * f_model_hz * SCALES.damping_to_model(c_full))


def identify_fem(s, freqs_hz=DEFAULT_FREQS_HZ) -> dict:
    values = [dynamic_stiffness(s, f) for f in freqs_hz]
    return {"freqs_hz": list(freqs_hz), "k_n_per_m": [v.real for v in values],
            "c_n_s_per_m": [v.imag / (2 * math.pi * f) for v, f in zip(values, freqs_hz)]}


def effective_delay_s(s, latency_s: float | None = None) -> float:
    """The link's delay, plus the surge sensor's when it is optical tracking (its frame
    latency, frame hold and filter, rthmt_mj/loop/tracking.py)."""
    from .tracking import sensor_delay_s

    latency = s.link.latency_s if latency_s is None else latency_s
    return latency + 0.5 * s.link.step_s / s.link.substeps + s.cycle_s + sensor_delay_s(s)


def critical_mass(s, fem_model: dict, latency_s: float | None = None) -> float:
    """The largest mass below which the linear model has a root in the right half plane."""
    from ..rig.params import TUNINGS

    kv = s.drive.kv_per_s or TUNINGS[s.drive.tuning]["kv_per_s"]
    k1 = k2 = s.rig.spring_stiffness_n_per_m
    a = k1 * kv / 95.8
    ks = k1 + k2
    tau = effective_delay_s(s, latency_s)
    f = np.asarray(fem_model["freqs_hz"])
    w = 2 * math.pi * f
    K = np.asarray(fem_model["k_n_per_m"]) + 1j * w * np.asarray(fem_model["c_n_s_per_m"])
    # interpolate K on a fine grid
    wf = np.linspace(w[0], w[-1], 4000)
    Kf = np.interp(wf, w, K.real) + 1j * np.interp(wf, w, K.imag)
    jw = 1j * wf
    Z = ks * jw / (jw + a) + a * Kf * np.exp(-jw * tau) / (jw + a)
    im = Z.imag
    crossings = np.flatnonzero((im[:-1] > 0) & (im[1:] <= 0))
    masses = []
    for i in crossings:
        frac = im[i] / (im[i] - im[i + 1])
        re = Z.real[i] + frac * (Z.real[i + 1] - Z.real[i])
        wc = wf[i] + frac * (wf[i + 1] - wf[i])
        if re > 0:
            masses.append(re / wc ** 2)
    return max(masses) if masses else 0.0


def predicted_stable(s, fem_model: dict, mass_kg: float, latency_s: float) -> bool:
    return mass_kg > critical_mass(s, fem_model, latency_s)
