"""Linear (Airy) waves in finite depth: elevation, particle velocity and acceleration.

Head seas travelling along +x. A regular wave, or a JONSWAP sea as a sum of components with
random phases. Built at full scale from the scenario and scaled to the basin by
rthmt_mj.scaling (heights by lambda, periods by sqrt(lambda)).
"""
from __future__ import annotations

import math

import numpy as np

from .spectrum import jonswap_components
from ..scaling import Scales

G_M_PER_S2 = 9.81


def wavenumber(omega: np.ndarray, depth_m: float) -> np.ndarray:
    """k from the dispersion relation omega^2 = g k tanh(k h), by Newton from deep water."""
    omega = np.asarray(omega, dtype=float)
    k = omega ** 2 / G_M_PER_S2
    for _ in range(50):
        th = np.tanh(k * depth_m)
        f = G_M_PER_S2 * k * th - omega ** 2
        df = G_M_PER_S2 * (th + k * depth_m * (1 - th ** 2))
        step = f / df
        k = k - step
        if np.all(np.abs(step) < 1e-12 * np.maximum(k, 1e-12)):
            break
    return k


class WaveField:
    """Components (amplitude m, omega rad/s, k 1/m, phase rad), model scale, and a smooth start
    at ``start_s`` over ``ramp_s``."""

    def __init__(self, amplitude_m, omega, depth_m: float, phase, start_s: float = 0.0,
                 ramp_s: float = 0.0):
        self.a = np.atleast_1d(np.asarray(amplitude_m, dtype=float))
        self.omega = np.atleast_1d(np.asarray(omega, dtype=float))
        self.phase = np.atleast_1d(np.asarray(phase, dtype=float))
        self.depth_m = depth_m
        self.k = wavenumber(self.omega, depth_m)
        self.start_s, self.ramp_s = start_s, ramp_s
        self._den = 1.0 - np.exp(-2 * self.k * depth_m)

    @classmethod
    def none(cls, depth_m: float) -> "WaveField":
        return cls([], [], depth_m, [])

    @classmethod
    def regular(cls, height_full_m: float, period_full_s: float, scales: Scales, depth_m: float,
                start_s: float, ramp_s: float) -> "WaveField":
        a = 0.5 * scales.length_to_model(height_full_m)
        omega = 2 * math.pi / scales.time_to_model(period_full_s)
        return cls([a], [omega], depth_m, [0.0], start_s, ramp_s)

    @classmethod
    def jonswap(cls, hs_full_m: float, tp_full_s: float, gamma: float, n: int, seed: int,
                scales: Scales, depth_m: float, start_s: float, ramp_s: float) -> "WaveField":
        omega, amp, phase = jonswap_components(hs_full_m, tp_full_s, gamma, n,
                                               np.random.default_rng(seed), 0.5)
        return cls(scales.length_to_model(1.0) * amp, omega * scales.time_to_full(1.0), depth_m,
                   phase, start_s, ramp_s)

    @property
    def active(self) -> bool:
        return self.a.size > 0

    def ramp(self, t_s: float) -> float:
        if t_s <= self.start_s:
            return 0.0
        if self.ramp_s <= 0 or t_s >= self.start_s + self.ramp_s:
            return 1.0
        return 0.5 * (1 - math.cos(math.pi * (t_s - self.start_s) / self.ramp_s))

    def kinematics(self, t_s: float, x_m: np.ndarray, z_m: np.ndarray):
        """(u, w, du/dt, dw/dt) at points (x, z) (z <= 0, below still water), each shaped
        like ``x_m``."""
        x = np.asarray(x_m, dtype=float)
        r = self.ramp(t_s)
        if r == 0.0 or not self.active:
            zero = np.zeros_like(x)
            return zero, zero, zero, zero
        z = np.minimum(np.asarray(z_m, dtype=float), 0.0)[:, None]
        k = self.k
        e1 = np.exp(k * z)
        e2 = np.exp(-k * (z + 2 * self.depth_m))
        c = (e1 + e2) / self._den  # cosh k(z+h) / sinh kh
        s = (e1 - e2) / self._den  # sinh k(z+h) / sinh kh
        theta = self.omega * t_s - k * x[:, None] + self.phase
        cos, sin = np.cos(theta), np.sin(theta)
        aw = r * self.a * self.omega
        aw2 = aw * self.omega
        u = (aw * c * cos).sum(axis=1)
        w = -(aw * s * sin).sum(axis=1)
        du = -(aw2 * c * sin).sum(axis=1)
        dw = -(aw2 * s * cos).sum(axis=1)
        return u, w, du, dw

    def phasors(self, x_m: np.ndarray, z_m: np.ndarray) -> np.ndarray:
        """Complex coefficients (5 M + 1, N) of the kinematics at fixed points (x, z), M of
        them: with E = exp(i (omega t - k dx + phase)), a surge dx of the points,
        u = Re(P[0:M] E), w = Im(P[M:2M] E), du/dt = Im(P[2M:3M] E), dw/dt = Re(P[3M:4M] E),
        eta = Re(P[4M:5M] E) and the squared envelope at x = 0 is |P[5M] E|^2 (see
        ``kinematics``, which this only rearranges)."""
        x = np.asarray(x_m, dtype=float)[:, None]
        z = np.minimum(np.asarray(z_m, dtype=float), 0.0)[:, None]
        k = self.k
        e1 = np.exp(k * z)
        e2 = np.exp(-k * (z + 2 * self.depth_m))
        c = (e1 + e2) / self._den
        s = (e1 - e2) / self._den
        shift = np.exp(-1j * k * x)
        aw = self.a * self.omega
        aw2 = aw * self.omega
        return np.vstack([aw * c * shift, -aw * s * shift, -aw2 * c * shift, -aw2 * s * shift,
                          self.a * shift, self.a[None, :].astype(complex)])

    def envelope2(self, t_s: float, x_m: float) -> float:
        """|A(t)|^2 at x: the squared wave envelope (elevation and its Hilbert transform)."""
        r = self.ramp(t_s)
        if r == 0.0 or not self.active:
            return 0.0
        theta = self.omega * t_s - self.k * x_m + self.phase
        re = float((self.a * np.cos(theta)).sum())
        im = float((self.a * np.sin(theta)).sum())
        return r * r * (re * re + im * im)

    def elevation(self, t_s: float, x_m):
        """Wave elevation (m) at x (a float or an array)."""
        x = np.asarray(x_m, dtype=float)
        r = self.ramp(t_s)
        if r == 0.0 or not self.active:
            return np.zeros_like(x) if x.ndim else 0.0
        theta = self.omega * t_s - self.k * x[..., None] + self.phase
        eta = r * (self.a * np.cos(theta)).sum(axis=-1)
        return eta if x.ndim else float(eta)
