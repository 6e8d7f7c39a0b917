"""Analytic elastic catenary of a homogeneous line, with frictionless seabed contact.

Anchor on the seabed at the origin, fairlead at horizontal distance X and height Z above it.
Unknowns: the horizontal tension H and the fairlead's vertical tension V (Irvine 1981, as in
MoorPy's and MAP's catenary). Used as the statics start and as an analytic test reference.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..diskcache import cache_folder, cached


@dataclass(frozen=True)
class CatenarySolution:
    horizontal_n: float
    vertical_fairlead_n: float
    grounded_length_m: float  # unstretched length resting on the seabed
    length_m: float
    weight_n_per_m: float
    ea_n: float

    @property
    def fairlead_tension_n(self) -> float:
        return math.hypot(self.horizontal_n, self.vertical_fairlead_n)

    @property
    def anchor_tension_n(self) -> float:
        va = max(self.vertical_fairlead_n - self.weight_n_per_m * self.length_m, 0.0)
        return math.hypot(self.horizontal_n, va) if self.grounded_length_m <= 0 else self.horizontal_n

    @property
    def touchdown_x_m(self) -> float:
        """Horizontal distance from the anchor to the touchdown point (stretched)."""
        return self.grounded_length_m * (1.0 + self.horizontal_n / self.ea_n)

    def profile(self, s_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(x, z) of the points at unstretched arc length ``s_m`` from the anchor."""
        H, w, EA, LB = self.horizontal_n, self.weight_n_per_m, self.ea_n, self.grounded_length_m
        s = np.asarray(s_m, dtype=float)
        if LB > 0:
            on = s <= LB
            u = np.where(on, 0.0, s - LB)
            x = np.where(on, s * (1 + H / EA),
                         LB * (1 + H / EA) + (H / w) * np.arcsinh(w * u / H) + H * u / EA)
            z = np.where(on, 0.0, (H / w) * (np.sqrt(1 + (w * u / H) ** 2) - 1)
                         + w * u * u / (2 * EA))
            return x, z
        va = self.vertical_fairlead_n - w * self.length_m
        v = va + w * s
        x = (H / w) * (np.arcsinh(v / H) - np.arcsinh(va / H)) + H * s / EA
        z = (H / w) * (np.sqrt(1 + (v / H) ** 2) - np.sqrt(1 + (va / H) ** 2)) + (va * s + w * s * s / 2) / EA
        return x, z


def _equations(H: float, V: float, X: float, Z: float, L: float, w: float, EA: float):
    if V >= w * L:  # fully suspended
        va = V - w * L
        fx = (H / w) * (math.asinh(V / H) - math.asinh(va / H)) + H * L / EA - X
        fz = (H / w) * (math.sqrt(1 + (V / H) ** 2) - math.sqrt(1 + (va / H) ** 2)) + (V * L - w * L * L / 2) / EA - Z
    else:
        LB = L - V / w
        fx = LB + (H / w) * math.asinh(V / H) + H * L / EA - X
        fz = (H / w) * (math.sqrt(1 + (V / H) ** 2) - 1) + V * V / (2 * EA * w) - Z
    return fx, fz


def solve_catenary(X: float, Z: float, length_m: float, weight_n_per_m: float, ea_n: float
                   ) -> CatenarySolution:
    """Solve for H and V; raises ValueError when no solution is found."""
    L, w, EA = length_m, weight_n_per_m, ea_n
    if X <= 0 or Z < 0 or L <= 0 or w <= 0 or EA <= 0:
        raise ValueError("catenary needs X > 0, Z >= 0, L, w, EA > 0")
    span = math.hypot(X, Z)
    # Start (Peyrot & Goulois): lambda from the slack ratio.
    if L <= span:
        lam = 0.2
    elif X == 0:
        lam = 1e6
    else:
        lam = math.sqrt(3 * ((L * L - Z * Z) / (X * X) - 1))
    h0 = max(abs(w * X / (2 * lam)), 1.0)
    v0 = w / 2 * (Z / math.tanh(lam) + L)
    v0 = min(max(v0, 1e-3 * w * L), 2 * w * L)

    # the solver's result, keyed on its inputs (floats by repr) and scipy's version: a start
    # reads it back bit for bit instead of importing scipy.optimize (issue 22)
    import scipy

    key = (f"catenary-X{X!r}-Z{Z!r}-L{L!r}-w{w!r}-EA{EA!r}-h{h0!r}-v{v0!r}"
           f"-scipy{scipy.__version__}")
    p = cached(cache_folder("RTHMT_CATENARY_CACHE", "catenary"), key,
               lambda: _root(X, Z, L, w, EA, h0, v0))
    if p is not None and not (isinstance(p, list) and len(p) == 2
                              and all(isinstance(v, float) for v in p)):
        p = _root(X, Z, L, w, EA, h0, v0)  # a damaged entry of the right key
    if p is None:
        raise ValueError("catenary did not converge")
    H, V = math.exp(p[0]), p[1]
    LB = max(L - V / w, 0.0)
    return CatenarySolution(H, V, LB, L, w, EA)


def _root(X, Z, L, w, EA, h0, v0) -> list[float] | None:
    """MINPACK's hybrid root (log H, V) from the start (h0, v0) and four scaled ones, or None."""
    from scipy import optimize

    def residual(p):
        H, V = math.exp(p[0]), p[1]
        fx, fz = _equations(H, V, X, Z, L, w, EA)
        return [fx / L, fz / L]

    for scale in (1.0, 0.3, 3.0, 0.1, 10.0):
        sol = optimize.root(residual, [math.log(h0 * scale), v0], method="hybr", tol=1e-13)
        if sol.success and max(abs(r) for r in residual(sol.x)) < 1e-10:
            return [float(sol.x[0]), float(sol.x[1])]
    return None
