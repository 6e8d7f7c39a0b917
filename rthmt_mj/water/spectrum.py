"""Environmental forcing for the rig: an irregular sea as a force series.

JONSWAP spectrum (Hs, Tp, gamma), random phases from the seed; the first-order force follows
the wave elevation (a flat force transfer function [assumption: no hull RAOs are given in the
thesis]) and the slow drift is Newman's approximation, proportional to the square of the
wave envelope with its mean removed. The series is built at full scale and handed to the rig
at model time; its standard deviation is set to ``force_std_model_n`` on the rig.
"""
from __future__ import annotations

import math

import numpy as np

from ..scaling import RIG, Scales


def jonswap(omega: np.ndarray, hs_m: float, tp_s: float, gamma: float) -> np.ndarray:
    """One-sided JONSWAP spectral density S(omega) (m^2 s/rad), DNV-RP-C205 3.5.5."""
    wp = 2 * math.pi / tp_s
    sigma = np.where(omega <= wp, 0.07, 0.09)
    alpha = 1 - 0.287 * math.log(gamma)
    s_pm = 5 / 16 * hs_m ** 2 * wp ** 4 * omega ** -5 * np.exp(-1.25 * (omega / wp) ** -4)
    return alpha * s_pm * gamma ** np.exp(-0.5 * ((omega - wp) / (sigma * wp)) ** 2)


def jonswap_components(hs_m: float, tp_s: float, gamma: float, n: int,
                       rng: np.random.Generator, low: float = 0.3, high: float = 3.0):
    """(omega, amplitude, phase) of ``n`` components between ``low`` and ``high`` times the
    peak frequency, each frequency jittered within its bin (no period repeats), random
    phases."""
    wp = 2 * math.pi / tp_s
    omega = np.linspace(low * wp, high * wp, n)
    dw = omega[1] - omega[0]
    omega = omega + rng.uniform(-0.5, 0.5, n) * dw
    amp = np.sqrt(2 * jonswap(omega, hs_m, tp_s, gamma) * dw)
    phase = rng.uniform(0, 2 * math.pi, n)
    return omega, amp, phase


def irregular_force_series(duration_model_s: float, dt_model_s: float, hs_m: float, tp_s: float,
                           gamma: float, force_std_model_n: float, seed: int,
                           drift_fraction: float = 0.3, scales: Scales = RIG,
                           n_components: int = 200) -> tuple[np.ndarray, np.ndarray]:
    """(t_model, force_model) at ``dt_model_s``: first-order plus slow-drift force, the drift
    carrying ``drift_fraction`` of the variance [assumption]."""
    omega, amp, phase = jonswap_components(hs_m, tp_s, gamma, n_components,
                                           np.random.default_rng(seed), 0.3)
    t_model = np.arange(0.0, duration_model_s + dt_model_s / 2, dt_model_s)
    t_full = scales.time_to_full(1.0) * t_model
    arg = np.outer(t_full, omega) + phase
    eta = (np.cos(arg) * amp).sum(axis=1)
    eta_q = (np.sin(arg) * amp).sum(axis=1)
    envelope2 = eta ** 2 + eta_q ** 2
    drift = envelope2 - envelope2.mean()

    def unit(x):
        s = x.std()
        return x / s if s > 0 else x

    force = math.sqrt(1 - drift_fraction) * unit(eta) + math.sqrt(drift_fraction) * unit(drift)
    return t_model, force_std_model_n * unit(force)
