"""The linear RTHMT loop of rthmt_mj.design.stability with two coupled DOFs (the 2-DOF rig: surge
and sway), and its critical carriage mass.

Each axis has its own loop as stability.py models it (a floater mass, its friction's
equivalent damping, its actuation identified on the twin along that axis with the others
held: A_i, B_i of rthmt_mj.design.actuation; the link chain H), and the FEM couples them: the
force it returns along axis i is -sum_j K_ij(i w) H x_j, K(i w) the lines' 2 x 2 dynamic
stiffness matrix (rthmt_mj.fem.stiffness.dynamic_stiffness's ``cross``: K_ij from the force
along i for the motion along j, full scale, converted by rthmt_mj.scaling), taken where the
run's FEM starts. Per axis the actuation's restoring term is affine in the FEM's force:

    -A_i + B_i (K H x)_i  =  Z0_i x_i + T_i (K x)_i,    Z0_i = -A_i,  T_i = B_i H,

and a root of the coupled loop sits at s = i w where

    det[ diag(-m_i w^2 + i w c_i) + Z0 I + T K(i w) ] = 0,   m_i = m + yoke_i,

m the carriage's mass, yoke_i what moves with it along axis i only (rthmt_mj.rig.Rig's
axis_mass_kg). The determinant is quadratic in m: two branches m_1,2(w); where one is real and
positive a pair of roots crosses the imaginary axis; the critical mass is the largest such m.
With K_xy = K_yx = 0 the branches are the two axes' own stability.mass_at and the critical mass
is the larger of the per-axis ones (stability.critical_mass).

Friction: per axis (each axis' rail has its own Coulomb friction), c_i = 2 F_k / (pi V0_i),
V0_i the carriage's wave velocity along i (stability.wave_velocity_m_per_s with that axis' share
of the sine and that axis' K at the wave period), solved with the mass as critical_mass does.
"""
from __future__ import annotations

import math

import numpy as np

from . import stability


def loop_terms(A: np.ndarray, B: np.ndarray, H: np.ndarray):
    """(Z0, T) of one axis at s = i w from its identified actuation (A, B) and the link H."""
    return -A, B * H


def branch_masses(w: np.ndarray, terms, K: np.ndarray, damping_n_s_per_m,
                  yoke_kg) -> np.ndarray:
    """(n, 2) complex: the two floater masses that put a root of the coupled loop at s = i w,
    K (n, 2, 2) model scale, ``terms`` each axis' (Z0, T) (loop_terms), ordered along w by
    continuity."""
    c, y = np.asarray(damping_n_s_per_m, float), np.asarray(yoke_kg, float)
    w2 = w ** 2
    (z0x, tx), (z0y, ty) = terms
    # det = (a_x - m w^2)(a_y - m w^2) - T_x T_y K_xy K_yx, a_i = i w c_i - yoke_i w^2 + Z0_i
    # + T_i K_ii
    a = [1j * w * c[i] - y[i] * w2 + z + t * K[:, i, i]
         for i, (z, t) in enumerate(terms)]
    half = 0.5 * (a[0] + a[1])
    root = np.sqrt((0.5 * (a[0] - a[1])) ** 2 + tx * ty * K[:, 0, 1] * K[:, 1, 0])
    m = np.column_stack([(half + root) / w2, (half - root) / w2])
    for i in range(1, len(w)):  # the square root's sign flips at its cut: follow each branch
        keep = abs(m[i, 0] - m[i - 1, 0]) + abs(m[i, 1] - m[i - 1, 1])
        swap = abs(m[i, 1] - m[i - 1, 0]) + abs(m[i, 0] - m[i - 1, 1])
        if swap < keep:
            m[i] = m[i, ::-1]
    return m


def _fine(f: np.ndarray, ff: np.ndarray, z: np.ndarray, polar: bool) -> np.ndarray:
    """z on the fine grid ``ff``, linear in log frequency: magnitude and unwrapped phase as
    stability.critical_mass interpolates K and H (``polar``), else real and imaginary parts
    (a cross term may pass through zero)."""
    lf, lff = np.log(f), np.log(ff)
    if polar:
        return np.exp(np.interp(lff, lf, np.log(np.abs(z)))
                      + 1j * np.interp(lff, lf, np.unwrap(np.angle(z))))
    return np.interp(lff, lf, z.real) + 1j * np.interp(lff, lf, z.imag)


def boundary(w: np.ndarray, m: np.ndarray) -> tuple[float, float]:
    """(mass, frequency Hz) of the largest real positive crossing of the branches (0, nan)."""
    best = (0.0, math.nan)
    if np.any(m[0].imag < 0):
        # negative damping at the band's lowest frequency: no mass is stable (stability.py)
        return math.inf, float(w[0] / (2 * math.pi))
    for b in range(m.shape[1]):
        im = m[:, b].imag
        for i in np.flatnonzero(np.sign(im[:-1]) != np.sign(im[1:])):
            frac = im[i] / (im[i] - im[i + 1])
            re = m[i, b].real + frac * (m[i + 1, b].real - m[i, b].real)
            if re > best[0]:
                best = (float(re), float((w[i] + frac * (w[i + 1] - w[i])) / (2 * math.pi)))
    return best


def critical_mass(axis_scenarios, axis_models, freqs_hz, K: np.ndarray, H: np.ndarray,
                  yoke_kg=(0.0, 0.0), cross: bool = True, friction: bool = True,
                  n_fine: int = 4000) -> dict:
    """The coupled loop's critical carriage mass (kg, without the yokes). ``axis_scenarios``:
    each axis as the stability model sees it (design.check.axis_scenario: its share of the
    sine), ``axis_models``: each axis' stability model dict (its K at the wave period for the
    friction's damping), ``K`` (n, 2, 2) model scale on ``freqs_hz``, ``H`` the link chain
    there. ``cross=False``: K_xy = K_yx = 0 (two separate loops). Returns the mass, the
    moving mass per axis (with its yoke), the crossing's frequency and the damping used."""
    f = np.asarray(freqs_hz, float)
    ff = np.geomspace(f[0], f[-1], n_fine)
    w = 2 * math.pi * ff
    Kf = np.empty((n_fine, 2, 2), complex)
    for i in (0, 1):
        for j in (0, 1):
            Kf[:, i, j] = (_fine(f, ff, K[:, i, j], polar=(i == j)) if (i == j or cross)
                           else 0.0)
    Hf = _fine(f, ff, np.asarray(H), polar=True)
    s0 = axis_scenarios[0]
    terms = [loop_terms(*stability.actuation(sa, ff, dof), Hf)
             for dof, sa in enumerate(axis_scenarios)]
    yoke = np.asarray(yoke_kg, float)

    def damping(mass):
        if not friction:
            return np.zeros(2)
        return np.array([stability.friction_damping(sa, md, None, (mass + y) or None, dof)
                         for dof, (sa, md, y) in enumerate(zip(axis_scenarios, axis_models,
                                                                yoke))])

    mass = s0.rig.carriage_mass_kg
    for _ in range(30):
        c = damping(mass)
        new, f_cross = boundary(w, branch_masses(w, terms, Kf, c, yoke))
        if abs(new - mass) < 1e-3:
            break
        mass = new
    return {"critical_mass_kg": new, "moving_mass_kg": [new + float(y) for y in yoke],
            "frequency_hz": f_cross, "damping_n_s_per_m": [float(x) for x in c]}
