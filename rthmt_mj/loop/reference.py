"""The numerical reference: the same floater without hardware. Ideal actuators (the springs'
force is exactly the FEM force plus the environmental force), no friction, no link delay: the
floater and the FEM in one loop, model scale, stepped at the PLC cycle with the FEM every
``fem_step_s`` (its force interpolated linearly over the step, MoorDyn's coupling).

One floater per coupled degree of freedom (rthmt_mj.loop.hybrid runs N): the carriage as
a point mass along each (with the mass that moves along it; GrippedMass: held until the
floater is coupled, then pulled by the decay's hand as the twin's), or the hull of rthmt_mj/rigs/hull/model/hull_in_water.xml in its
basin (MuJoCo, the same water and waves) with the springs taken off and the force put where
the springs put it: at the deck hooks.
"""
from __future__ import annotations

import dataclasses

import mujoco
import numpy as np

from ..fem.system import MooringSystem, translate
from ..scaling import RIG, Scales
from .hand import Hand


class PointMass:
    def __init__(self, mass_kg: float, surge0_m: float):
        self.mass_kg, self.x, self.v = mass_kg, surge0_m, 0.0

    def step(self, force_n: float, dt_s: float) -> tuple[float, float]:
        self.v += force_n / self.mass_kg * dt_s
        self.x += self.v * dt_s
        return self.x, self.v


class GrippedMass(PointMass):
    """A PointMass that stands at rest for ``hold_cycles`` (the FEM running, the floater not
    yet coupled) and is then free, with the decay's hand (rthmt_mj/loop/hand.py) pulling it by
    ``pull_m`` (0: no hand) from where it stands, as the loop's hand pulls the twin's floater:
    the same grip, the same smooth step, let go at the same time. ``t0_s``: the clock of the
    first step (the cycle's start, as the loop's hand reads it)."""

    def __init__(self, mass_kg: float, surge0_m: float, hold_cycles: int, pull_m: float,
                 pull_s: float, t0_s: float, dt_s: float):
        super().__init__(mass_kg, surge0_m)
        self.hold, self.pull, self.pull_s = hold_cycles, pull_m, pull_s
        self.t0, self.dt, self.k = t0_s, dt_s, 0
        self.hand = None

    def step(self, force_n: float, dt_s: float) -> tuple[float, float]:
        k, self.k = self.k, self.k + 1
        if k < self.hold:
            return self.x, self.v
        t = self.t0 + k * self.dt
        if k == self.hold and self.pull:
            self.hand = Hand(self.x, self.pull, t, self.pull_s, self.mass_kg)
        if self.hand is not None:
            force_n += self.hand.force(t, self.x, self.v)
        return super().step(force_n, dt_s)


class FloatingHull:
    """The hull alone in the basin, from rest at ``surge0_m`` (heave and pitch as given), its
    clock at ``t0_s`` so that it meets the same waves as the run."""

    def __init__(self, scenario, scales: Scales, surge0_m: float, heave0_m: float,
                 pitch0_rad: float, t0_s: float):
        from ..rig.model import RigModel

        rig = dataclasses.replace(scenario.rig, springs_attached=False)
        self.m = m = RigModel(rig, water=scenario.water, scales=scales, seed=scenario.seed)
        d = m.data
        d.qpos[m.q_carriage], d.qpos[m.q_heave], d.qpos[m.q_pitch] = surge0_m, heave0_m, pitch0_rad
        d.qvel[:] = 0.0
        d.time = t0_s
        mujoco.mj_forward(m.model, d)
        self.body = m.model.body(m.floater_body).id
        self.hook = np.array(m.model.site("hull_hook_left").pos, dtype=float)
        self.nsub = None

    def step(self, force_n: float, dt_s: float) -> tuple[float, float]:
        m = self.m
        d = m.data
        if self.nsub is None:
            self.nsub = max(1, int(round(dt_s / m.model.opt.timestep)))
        xmat = d.xmat[self.body].reshape(3, 3)
        point = d.xpos[self.body] + xmat @ np.array([0.0, 0.0, self.hook[2]])
        d.qfrc_applied[:] = 0.0
        mujoco.mj_applyFT(m.model, d, np.array([force_n, 0.0, 0.0]), np.zeros(3), point,
                          self.body, d.qfrc_applied)
        m.step(self.nsub)
        return m.carriage_position_m(), m.carriage_velocity_m_per_s()


def simulate(fem: MooringSystem, floaters, start_m, env_force_n: np.ndarray, dt_s: float,
             fem_step_s: float, scales: Scales = RIG, x0_coupled: np.ndarray | None = None,
             axes=(0,)) -> np.ndarray:
    """Position (model scale, m) of each coupled DOF at each cycle, from ``start_m`` at rest,
    under the environmental forces ``env_force_n`` (N, per cycle: (n,) for one DOF, (n, N)):
    ``floaters`` one per DOF along ``axes`` (FEM axes), a PointMass each or the FloatingHull
    (one DOF); the FEM's coupled points start from ``x0_coupled`` (default its deck's) moved
    by ``start_m``. One DOF: ``floaters``, ``start_m`` may be the floater and its surge, and
    the result is (n,); N DOF: (n, N)."""
    one = not isinstance(floaters, (list, tuple))
    floaters = [floaters] if one else list(floaters)
    start = [float(start_m)] if np.ndim(start_m) == 0 else [float(x) for x in start_m]
    axes = tuple(axes)
    env = np.asarray(env_force_n, float).reshape(len(env_force_n), -1)
    n, dofs = len(env), range(len(floaters))
    ratio = max(1, int(round(fem_step_s / dt_s)))
    h_full = scales.time_to_full(ratio * dt_s)
    x0 = (fem.coupled_x0 if x0_coupled is None else x0_coupled).reshape(-1, 3).copy()

    def coupled(pos, vel):
        if len(axes) == 1:
            return translate(x0, scales.length_to_full(pos[0]),
                             scales.velocity_to_full(vel[0]), axes[0])
        c, v = x0.copy(), np.zeros_like(x0)
        for a, x, u in zip(axes, pos, vel):
            c[:, a] += scales.length_to_full(x)
            v[:, a] = scales.velocity_to_full(u)
        return c, v

    def forces(f):
        f = f.reshape(-1, 3)
        return [scales.force_to_model(float(f[:, a].sum())) for a in axes]

    pos, vel = list(start), [0.0] * len(start)
    f_prev = f_next = forces(fem.initialize(coupled(pos, vel)[0].ravel()))
    out = np.empty((n, len(floaters)))
    t_full = 0.0
    for k in range(n):
        j = k % ratio
        if j == 0:
            c, v = coupled(pos, vel)
            f_prev = f_next
            f_next = forces(fem.step(c.ravel(), v.ravel(), t_full, h_full))
            t_full += h_full
        for i in dofs:
            f = f_prev[i] + (f_next[i] - f_prev[i]) * (j + 0.5) / ratio
            pos[i], vel[i] = floaters[i].step(f + env[k, i], dt_s)
        out[k] = pos
    return out[:, 0] if one else out


def desired_force(fem, t_s: np.ndarray, x_m: np.ndarray, start_s: float, step_s: float,
                  scales: Scales = RIG, x0_coupled: np.ndarray | None = None,
                  axes: tuple[int, ...] = (0,)) -> np.ndarray:
    """The benchmark's desired force (model scale, N, per sample of ``t_s``): a fresh FEM
    ``fem``, in static equilibrium at the recorded position at ``start_s`` (where the run's
    FEM started), driven along the recorded motion ``x_m`` (model scale, (n,) or (n, len(axes)))
    at its own step ``step_s`` (model time; full scale inside), with no link: each step
    moves the coupled points from the recorded position at its start to the one at its end.
    Between steps the force is interpolated linearly; NaN before ``start_s``.

    Returns (n,) for one axis, (n, len(axes)) otherwise."""
    x = np.asarray(x_m, float).reshape(len(t_s), -1)
    x0 = (fem.coupled_x0 if x0_coupled is None else x0_coupled).reshape(-1, 3).copy()
    i0 = int(np.searchsorted(t_s, start_s - 1e-9))
    n_steps = int((t_s[-1] - t_s[i0]) / step_s + 1e-9)  # whole steps: NaN after the last
    grid = t_s[i0] + step_s * np.arange(n_steps + 1)
    pos = np.column_stack([np.interp(grid, t_s, x[:, a]) for a in range(x.shape[1])])
    h_full = scales.time_to_full(step_s)

    def coupled(p, v=None):
        c = x0.copy()
        for j, axis in enumerate(axes):
            c[:, axis] += scales.length_to_full(p[j])
        vel = np.zeros_like(c)
        if v is not None:
            for j, axis in enumerate(axes):
                vel[:, axis] = scales.velocity_to_full(v[j])
        return c, vel

    c, _ = coupled(pos[0])
    f = fem.initialize(c.ravel()).reshape(-1, 3)
    forces = np.empty((n_steps + 1, len(axes)))
    forces[0] = [f[:, a].sum() for a in axes]
    t_full = 0.0
    for i in range(n_steps):
        v = (pos[i + 1] - pos[i]) / step_s
        c, vel = coupled(pos[i], v)
        f = fem.step(c.ravel(), vel.ravel(), t_full, h_full).reshape(-1, 3)
        t_full += h_full
        forces[i + 1] = [f[:, a].sum() for a in axes]
    out = np.full((len(t_s), len(axes)), np.nan)
    keep = (t_s >= grid[0]) & (t_s <= grid[-1])
    for j in range(len(axes)):
        out[keep, j] = scales.force_to_model(1.0) * np.interp(t_s[keep], grid, forces[:, j])
    return out[:, 0] if len(axes) == 1 else out
