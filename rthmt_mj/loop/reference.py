"""The numerical reference: the same floater without hardware. Ideal actuators (the springs'
force is exactly the FEM force plus the environmental force), no friction, no link delay: the
carriage mass and the FEM in one loop, model scale, stepped at the PLC cycle with the FEM
every ``fem_step_s`` (its force interpolated linearly over the step, MoorDyn's coupling).
"""
from __future__ import annotations

import numpy as np

from ..fem.system import MooringSystem, translate
from ..scaling import RIG, Scales


def simulate(fem: MooringSystem, mass_kg: float, surge0_m: float, env_force_n: np.ndarray,
             dt_s: float, fem_step_s: float, scales: Scales = RIG, water_force=None,
             t0_s: float = 0.0) -> np.ndarray:
    """Surge (model scale, m) at each cycle, from ``surge0_m`` at rest, under the environmental
    force series ``env_force_n`` (N, one value per cycle). A hull in water: ``mass_kg``
    includes its surge added mass and ``water_force(t_s, x_m, v_m_per_s)`` gives the water's
    surge load (rthmt_mj.water.hydro), with the run's clock starting at ``t0_s``."""
    SCALES = scales
    n = len(env_force_n)
    ratio = max(1, int(round(fem_step_s / dt_s)))
    h_model = ratio * dt_s
    h_full = SCALES.time_to_full(h_model)
    x0 = fem.coupled_x0.reshape(-1, 3).copy()
    coupled, _ = translate(x0, SCALES.length_to_full(surge0_m))
    f_prev = SCALES.force_to_model(float(fem.initialize(coupled.ravel()).reshape(-1, 3)[:, 0].sum()))
    f_next = f_prev
    x, v = surge0_m, 0.0
    out = np.empty(n)
    t_full = 0.0
    for k in range(n):
        j = k % ratio
        if j == 0:
            coupled, vel = translate(x0, SCALES.length_to_full(x), SCALES.velocity_to_full(v), 0)
            f_prev = f_next
            force = fem.step(coupled.ravel(), vel.ravel(), t_full, h_full).reshape(-1, 3)
            t_full += h_full
            f_next = SCALES.force_to_model(float(force[:, 0].sum()))
        f = f_prev + (f_next - f_prev) * (j + 0.5) / ratio
        if water_force is not None:
            f += water_force(t0_s + k * dt_s, x, v)
        v += (f + env_force_n[k]) / mass_kg * dt_s
        x += v * dt_s
        out[k] = x
    return out
