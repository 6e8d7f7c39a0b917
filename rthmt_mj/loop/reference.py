"""The numerical reference: the same floater without hardware. Ideal actuators (the springs'
force is exactly the FEM force plus the environmental force), no friction, no link delay: the
floater and the FEM in one loop, model scale, stepped at the PLC cycle with the FEM every
``fem_step_s`` (its force interpolated linearly over the step, MoorDyn's coupling).

The floater is the carriage as a point mass, or the hull of models/hull_in_water.xml in its
basin (MuJoCo, the same water and waves) with the springs taken off and the force put where
the springs put it: at the deck hooks.
"""
from __future__ import annotations

import dataclasses

import mujoco
import numpy as np

from ..fem.system import MooringSystem, translate
from ..scaling import RIG, Scales


class PointMass:
    def __init__(self, mass_kg: float, surge0_m: float):
        self.mass_kg, self.x, self.v = mass_kg, surge0_m, 0.0

    def step(self, force_n: float, dt_s: float) -> tuple[float, float]:
        self.v += force_n / self.mass_kg * dt_s
        self.x += self.v * dt_s
        return self.x, self.v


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


def simulate(fem: MooringSystem, floater, surge0_m: float, env_force_n: np.ndarray,
             dt_s: float, fem_step_s: float, scales: Scales = RIG) -> np.ndarray:
    """Surge (model scale, m) at each cycle, from ``surge0_m`` at rest, under the environmental
    force series ``env_force_n`` (N, one value per cycle); ``floater`` a PointMass or a
    FloatingHull."""
    n = len(env_force_n)
    ratio = max(1, int(round(fem_step_s / dt_s)))
    h_full = scales.time_to_full(ratio * dt_s)
    x0 = fem.coupled_x0.reshape(-1, 3).copy()
    coupled, _ = translate(x0, scales.length_to_full(surge0_m))
    f_prev = scales.force_to_model(float(fem.initialize(coupled.ravel()).reshape(-1, 3)[:, 0].sum()))
    f_next = f_prev
    x, v = surge0_m, 0.0
    out = np.empty(n)
    t_full = 0.0
    for k in range(n):
        j = k % ratio
        if j == 0:
            coupled, vel = translate(x0, scales.length_to_full(x), scales.velocity_to_full(v), 0)
            f_prev = f_next
            force = fem.step(coupled.ravel(), vel.ravel(), t_full, h_full).reshape(-1, 3)
            t_full += h_full
            f_next = scales.force_to_model(float(force[:, 0].sum()))
        f = f_prev + (f_next - f_prev) * (j + 0.5) / ratio
        x, v = floater.step(f + env_force_n[k], dt_s)
        out[k] = x
    return out


def simulate_2d(fem: MooringSystem, x0: np.ndarray, masses_kg: tuple[float, float],
                start_m: tuple[float, float], env_x_n: np.ndarray, env_y_n: np.ndarray,
                dt_s: float, fem_step_s: float, scales: Scales = RIG) -> np.ndarray:
    """The 2-DOF rig's reference: the carriage as a point mass in surge and sway (each axis
    with its yoke's mass), the FEM's coupled points ``x0`` (n, 3) moved in x and y, the
    environmental forces per cycle. Returns (n, 2) surge and sway, model scale."""
    n = len(env_x_n)
    ratio = max(1, int(round(fem_step_s / dt_s)))
    h_full = scales.time_to_full(ratio * dt_s)
    floaters = [PointMass(masses_kg[0], start_m[0]), PointMass(masses_kg[1], start_m[1])]
    coupled, _ = translate(x0, [scales.length_to_full(x) for x in start_m])
    f = fem.initialize(coupled.ravel()).reshape(-1, 3)
    f_prev = f_next = scales.force_to_model(1.0) * np.array([f[:, 0].sum(), f[:, 1].sum()])
    out = np.empty((n, 2))
    t_full = 0.0
    pos, vel = list(start_m), [0.0, 0.0]
    for k in range(n):
        j = k % ratio
        if j == 0:
            coupled, v = translate(x0, [scales.length_to_full(x) for x in pos],
                                   [scales.velocity_to_full(u) for u in vel])
            f_prev = f_next
            f = fem.step(coupled.ravel(), v.ravel(), t_full, h_full).reshape(-1, 3)
            t_full += h_full
            f_next = scales.force_to_model(1.0) * np.array([f[:, 0].sum(), f[:, 1].sum()])
        force = f_prev + (f_next - f_prev) * (j + 0.5) / ratio
        for axis, env in ((0, env_x_n[k]), (1, env_y_n[k])):
            pos[axis], vel[axis] = floaters[axis].step(float(force[axis]) + env, dt_s)
        out[k] = pos
    return out
