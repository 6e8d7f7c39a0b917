"""Nodal forces of the mooring lines and their derivatives, vectorized over all elements.

``evaluate(mesh, env, X, V, jacobian)`` returns the net external+internal force on every node
(N, no inertia) and, if asked, the tangent blocks: per element the axial stiffness and damping
3x3 blocks (K_e, C_e), per node the local stiffness, damping and mass blocks. Full scale SI.

Physics: tension-only axial stiffness EA with geometric stiffness, axial damping BA (MoorDyn's
form T_d = BA dl/dt / L0), submerged weight, Morison drag normal (Cd, diameter d) and
tangential (CdAx, area pi d) relative to the current, added mass normal (Ca) and tangential
(CaAx), seabed spring-damper (kBot, cBot per contact area d dl) with Coulomb friction
regularized below ``friction_velocity``, point masses, volumes and drag areas at free points,
optional Rayleigh damping (mass- and stiffness-proportional).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .model import Mesh, hydro_direction_ends

EYE = np.eye(3)
# Kinks smoothed for Newton [assumption: far below any strain or penetration that matters:
# 1e-5 strain is 0.2 mm on a 19 m element; 1 mm penetration is 1/8 of the static one].
SLACK_STRAIN = 1e-5
SEABED_BLEND_M = 1e-3


@dataclass(frozen=True)
class Environment:
    depth_m: float
    rho_kg_m3: float
    g_m_s2: float
    kbot_pa_per_m: float
    cbot_pa_s_per_m: float
    friction_coefficient: float
    current_profile: tuple[tuple[float, float], ...] = ()
    current_heading_deg: float = 0.0
    # below this sliding speed seabed friction is viscous [assumption: 0.01 m/s, as MoorPy's
    # and MoorDyn's regularizations are of this order]
    friction_velocity_m_per_s: float = 0.01
    rayleigh_mass_per_s: float = 0.0
    rayleigh_stiffness_s: float = 0.0
    # the direction drag and added mass take at each element half (model.hydro_direction_ends):
    # "node", MoorDyn's node tangent, or "element", each half its own element's
    hydro_directions: str = "element"


def soft_ramp(x: np.ndarray, e0: float) -> tuple[np.ndarray, np.ndarray]:
    """max(x, 0) with a C1 blend over +-e0, so Newton sees no kink: (value, slope). Used for
    tension-only strain and seabed penetration; rthmt_mj.fem.kernels has the scalar twin."""
    value = np.where(x > e0, x, np.where(x < -e0, 0.0, np.clip(x + e0, 0.0, None) ** 2 / (4 * e0)))
    slope = np.where(x > e0, 1.0, np.where(x < -e0, 0.0, (x + e0) / (2 * e0)))
    return value, slope


def current_at(env: Environment, z: np.ndarray) -> np.ndarray | None:
    """Current velocity (n, 3) at heights ``z`` (negative below the surface), or None."""
    if not env.current_profile:
        return None
    depths = np.array([p[0] for p in env.current_profile])
    speeds = np.array([p[1] for p in env.current_profile])
    speed = np.interp(-z, depths, speeds, left=speeds[0], right=0.0)
    heading = np.deg2rad(env.current_heading_deg)
    out = np.zeros((len(z), 3))
    out[:, 0] = speed * np.cos(heading)
    out[:, 1] = speed * np.sin(heading)
    return out


class Evaluator:
    """Holds the per-mesh constants so each evaluation allocates as little as possible."""

    def __init__(self, mesh: Mesh, env: Environment):
        self.mesh, self.env = mesh, env
        rho = env.rho_kg_m3
        m = mesh
        area = np.pi / 4 * m.d ** 2
        half = 0.5 * m.L0
        self.half = half
        self.k_drag_n = 0.5 * rho * m.cdn * m.d * half  # per element half
        self.k_drag_t = 0.5 * rho * m.cdt * np.pi * m.d * half
        self.madd_n = rho * area * half * m.can
        self.madd_t = rho * area * half * m.cat
        self.mstruct = m.m * half
        self.weight_half = m.w * half
        self.ba = m.BA + env.rayleigh_stiffness_s * m.EA
        nn = len(m.X0)
        # node-level constants
        self.node_weight = np.zeros((nn, 3))
        self.node_weight[:, 2] = -(m.Sa @ self.weight_half + m.Sb @ self.weight_half)
        self.node_weight[:, 2] += -m.node_mass * env.g_m_s2 + rho * env.g_m_s2 * m.node_volume
        self.contact_area = m.Sa @ (m.d * half) + m.Sb @ (m.d * half)
        self.node_mass_iso = (m.Sa @ self.mstruct + m.Sb @ self.mstruct + m.node_mass
                              + rho * m.node_volume * m.node_ca)
        self.has_point_drag = bool(np.any(m.node_cda > 0))
        self.broken = np.zeros(len(m.L0), dtype=bool)
        self.hydro_from, self.hydro_to = hydro_direction_ends(m, env.hydro_directions)
        # Along the chains every node is end a of at most one element and end b of at most
        # one, so scattering element-end values to nodes is a plain indexed add.
        if len(np.unique(m.a)) != len(m.a) or len(np.unique(m.b)) != len(m.b):
            raise ValueError("mesh is not a set of chains")

    def damper_engagement(self, X: np.ndarray) -> np.ndarray:
        raw = -self.env.depth_m - X[:, 2]
        return soft_ramp(raw, SEABED_BLEND_M)[1]

    def tangents(self, X: np.ndarray) -> np.ndarray:
        """The drag and added-mass direction at each element end, (ne, 2, 3)."""
        dX = X[self.hydro_to] - X[self.hydro_from]
        return dX / np.sqrt(np.einsum("ijk,ijk->ij", dX, dX))[:, :, None]

    def evaluate(self, X: np.ndarray, V: np.ndarray, jacobian: bool = True,
                 hydro_tangent: np.ndarray | None = None,
                 damper_engagement: np.ndarray | None = None):
        """``hydro_tangent``: directions for drag and added mass at each element end (ne, 2,
        3; ``tangents``), held over a time
        step (lagged) so that the hydrodynamic forces are exactly linear in the velocities
        within Newton; None uses the present directions. ``damper_engagement``: likewise, how
        far each node's seabed damper is engaged (0..1), held over the step; cBot is a very
        stiff damper and a contact switch inside Newton would make it cycle."""
        m, env = self.mesh, self.env
        a, b = m.a, m.b
        dX = X[b] - X[a]
        length = np.sqrt(np.einsum("ij,ij->i", dX, dX))
        t = dX / length[:, None]
        dV = V[b] - V[a]
        ldot = np.einsum("ij,ij->i", dV, t)
        strain = length / m.L0 - 1.0
        EA = np.where(self.broken, 0.0, m.EA)
        ba = np.where(self.broken, 0.0, self.ba)
        # tension-only, with a C1 blend over +-SLACK_STRAIN so that Newton sees no kink
        elastic, slope = soft_ramp(strain, SLACK_STRAIN)
        T = EA * elastic + ba * ldot / m.L0
        Tt = T[:, None] * t
        F = self.node_weight.copy()
        F[a] += Tt
        F[b] -= Tt

        # drag and added mass on element halves, relative to the current
        U = current_at(env, X[:, 2])
        Vr = -V if U is None else U - V
        vra, vrb = Vr[a], Vr[b]
        blocks = {}
        tt = t[:, :, None] * t[:, None, :]
        th2 = self.tangents(X) if hydro_tangent is None else hydro_tangent
        tths = {}
        for k, (end, vr, idx) in enumerate((("a", vra, a), ("b", vrb, b))):
            th = th2[:, k]
            tth = tths[end] = th[:, :, None] * th[:, None, :]
            vt_mag = np.einsum("ij,ij->i", vr, th)
            vt = vt_mag[:, None] * th
            vn = vr - vt
            vn_mag = np.sqrt(np.einsum("ij,ij->i", vn, vn))
            fd = (self.k_drag_n * vn_mag)[:, None] * vn + (self.k_drag_t * np.abs(vt_mag))[:, None] * vt
            F[idx] += fd
            if jacobian:
                # C = -dF/dV = dF/dvr
                safe = np.where(vn_mag > 1e-9, vn_mag, 1.0)
                vnvn = vn[:, :, None] * vn[:, None, :] / safe[:, None, None]
                Cd = (self.k_drag_n * vn_mag)[:, None, None] * (EYE - tth) \
                    + self.k_drag_n[:, None, None] * vnvn \
                    + (2.0 * self.k_drag_t * np.abs(vt_mag))[:, None, None] * tth
                blocks["C" + end] = Cd
        if self.has_point_drag:
            speed = np.sqrt(np.einsum("ij,ij->i", Vr, Vr))
            F += (0.5 * env.rho_kg_m3 * m.node_cda * speed)[:, None] * Vr

        # seabed: spring-damper normal force, regularized Coulomb friction
        # seabed penetration, C1-blended over +-SEABED_BLEND_M
        raw = -env.depth_m - X[:, 2]
        pen, dpen = soft_ramp(raw, SEABED_BLEND_M)
        contact = raw > -SEABED_BLEND_M
        if damper_engagement is not None:
            contact = contact | (damper_engagement > 0)
        Kz = np.zeros(len(X))
        Cz = np.zeros(len(X))
        Cf = np.zeros(len(X))
        if contact.any():
            area = self.contact_area
            engage = dpen if damper_engagement is None else damper_engagement
            fz = (env.kbot_pa_per_m * pen - env.cbot_pa_s_per_m * engage * V[:, 2]) * area
            F[:, 2] += fz
            Kz = np.where(contact, env.kbot_pa_per_m * area * dpen, 0.0)
            Cz = env.cbot_pa_s_per_m * area * engage
            if env.friction_coefficient > 0:
                vh = V[:, :2]
                speed = np.sqrt(np.einsum("ij,ij->i", vh, vh))
                cf = env.friction_coefficient * np.maximum(fz, 0.0) / np.maximum(
                    speed, env.friction_velocity_m_per_s)
                F[:, :2] -= cf[:, None] * vh
                Cf = cf
        if env.rayleigh_mass_per_s:
            F -= (env.rayleigh_mass_per_s * self.node_mass_iso)[:, None] * V
        if not jacobian:
            return F, T, None

        # tangent blocks
        EAL = EA * slope / m.L0
        geo = np.maximum(T, 0.0) / length
        Ke = EAL[:, None, None] * tt + geo[:, None, None] * (EYE - tt)
        Ce = (ba / m.L0)[:, None, None] * tt
        nn = len(X)
        Mloc = self.node_mass_iso[:, None, None] * EYE
        for end, idx in (("a", a), ("b", b)):
            tth = tths[end]
            Mloc[idx] += self.madd_n[:, None, None] * (EYE - tth) + self.madd_t[:, None, None] * tth
        Cloc = np.zeros((nn, 3, 3))
        Cloc[a] += blocks["Ca"]
        Cloc[b] += blocks["Cb"]
        Cloc[:, 0, 0] += Cf
        Cloc[:, 1, 1] += Cf
        Cloc[:, 2, 2] += Cz
        if env.rayleigh_mass_per_s:
            Cloc += (env.rayleigh_mass_per_s * self.node_mass_iso)[:, None, None] * EYE
        Kloc = np.zeros((nn, 3, 3))
        Kloc[:, 2, 2] = Kz
        return F, T, (Ke, Ce, Kloc, Cloc, Mloc)


def force_components(ev: Evaluator, X: np.ndarray, V: np.ndarray) -> dict[str, np.ndarray]:
    """The nodal forces of ``Evaluator.evaluate`` split by kind, for a comparison with
    MoorDyn's node by node (studies/fem_node_compare.py): ``weight`` (submerged, with point
    masses and volumes), ``axial`` (tension and internal damping), ``drag`` (Morison drag of
    the element halves and point drag), ``seabed`` (contact and friction), each (nn, 3) N, and
    ``mass`` (nn, 3, 3) kg, structural plus added, with the present element directions. Their
    sum is evaluate's force (no lagged directions, no Rayleigh damping)."""
    m, env = ev.mesh, ev.env
    F, _, blocks = ev.evaluate(X, V, jacobian=True)
    a, b = m.a, m.b
    dX = X[b] - X[a]
    length = np.sqrt(np.einsum("ij,ij->i", dX, dX))
    t = dX / length[:, None]
    ldot = np.einsum("ij,ij->i", V[b] - V[a], t)
    elastic, _ = soft_ramp(length / m.L0 - 1.0, SLACK_STRAIN)
    T = np.where(ev.broken, 0.0, m.EA) * elastic + np.where(ev.broken, 0.0, ev.ba) * ldot / m.L0
    axial = np.zeros_like(X)
    np.add.at(axial, a, T[:, None] * t)
    np.add.at(axial, b, -T[:, None] * t)
    seabed = np.zeros_like(X)
    raw = -env.depth_m - X[:, 2]
    pen, dpen = soft_ramp(raw, SEABED_BLEND_M)
    fz = (env.kbot_pa_per_m * pen - env.cbot_pa_s_per_m * dpen * V[:, 2]) * ev.contact_area
    contact = raw > -SEABED_BLEND_M
    seabed[:, 2] = np.where(contact, fz, 0.0)
    if env.friction_coefficient > 0:
        vh = V[:, :2]
        speed = np.sqrt(np.einsum("ij,ij->i", vh, vh))
        cf = env.friction_coefficient * np.maximum(seabed[:, 2], 0.0) / np.maximum(
            speed, env.friction_velocity_m_per_s)
        seabed[:, :2] = -cf[:, None] * vh
    weight = ev.node_weight.copy()
    # drag (the element halves' Morison drag and the points'): the rest of evaluate's force
    drag = F - weight - axial - seabed
    if env.rayleigh_mass_per_s:
        drag += (env.rayleigh_mass_per_s * ev.node_mass_iso)[:, None] * V
    return {"weight": weight, "axial": axial, "drag": drag, "seabed": seabed,
            "mass": blocks[4], "force": F}
