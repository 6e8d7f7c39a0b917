"""The FEM's side of the link for a rig package's coupled degrees of freedom (1 to 6): at
each link step the displacements the PLC sends (full scale) move the FEM's coupled points,
the FEM steps its sub-steps, and the force along each coupled axis goes into the link model.

One piece for every rig: the 1-DOF rigs' surge, the 2-DOF rig's surge and sway. The
coupled points move rigidly by the displacement of each DOF along its axis (rig.toml
[[coupled]] axis); the velocity is the link step's difference, held over the sub-steps.
"""
from __future__ import annotations

import math

import numpy as np

from ..fem.system import FEMDivergence, translate


class FemCoupling:
    """``to_fem`` / ``from_fem``: the PLC symbols of each coupled DOF (what the PLC sends,
    what it receives); ``fem_time``, ``fault``: the link's. ``x0``: the coupled points at
    rest (full scale, (n, 3))."""

    def __init__(self, fem, x0, axes, link, scales, link_step_s: float, substeps: int,
                 to_fem, from_fem, fem_time, fault, substep_prediction: str = "linear"):
        self.fem, self.x0, self.axes = fem, x0, tuple(axes)
        # link.substep_prediction (link/model.py): "linear" moves sub-step j on by v j h,
        # "hold" keeps the link step's surge for all of its sub-steps, "smooth" a continuous
        # path to linear's end point (exchange)
        self.lead = 0.0 if substep_prediction == "hold" else 1.0
        self.smooth = substep_prediction == "smooth"
        self.link, self.scales = link, scales
        self.substeps = substeps
        self.step_full = scales.time_to_full(link_step_s)
        self.h_model = link_step_s / substeps
        self.h_full = scales.time_to_full(self.h_model)
        self.to_fem, self.from_fem = list(to_fem), list(from_fem)
        self.sym_time, self.sym_fault = fem_time, fault
        n = len(self.axes)
        self.last = (0.0,) * n  # the FEM's newest force per coupled DOF, full scale
        self.prev = (0.0,) * n
        self.active = False
        self.time_full = 0.0
        # the coupled axes in a row (x; x, y; ...) move with one translate, as the loops did
        a0 = self.axes[0]
        self._in_row = self.axes == tuple(range(a0, a0 + n))

    def _move(self, x, v):
        if len(x) == 1:
            return translate(self.x0, x[0], v[0], axis=self.axes[0])
        if self._in_row:
            return translate(self.x0, x, v, axis=self.axes[0])
        pos = np.array(self.x0, dtype=float).reshape(-1, 3)
        vel = np.zeros_like(pos)
        for a, xa, va in zip(self.axes, x, v):
            pos[:, a] += xa
            vel[:, a] = va
        return pos, vel

    def _forces(self, f: np.ndarray) -> tuple:
        f = f.reshape(-1, 3)
        return tuple(float(f[:, a].sum()) for a in self.axes)

    def value(self):
        """What the link carries: the force (1 DOF) or the forces per DOF."""
        return self.last[0] if len(self.last) == 1 else self.last

    def positions(self) -> tuple:
        return tuple(s.get() for s in self.to_fem)

    def start(self, t_s: float) -> None:
        """Static equilibrium at the displacement the PLC sends now: the FEM starts where the
        floater is, so its first force asks for no jump (thesis 6.3)."""
        x = self.positions()
        coupled, _ = self._move(x, (0.0,) * len(x))
        self.last = self._forces(self.fem.initialize(coupled.ravel()))
        self.link.reset(self.value())
        for sym, f in zip(self.from_fem, self.last):
            sym.set(f)
        self.sym_time.set(self.scales.time_to_full(t_s))
        self.prev = x
        self.path = x  # "smooth": where the coupled points are, and their velocity
        self.path_v = (0.0,) * len(x)
        self.time_full = 0.0
        self.active = True

    def exchange(self, t_s: float, result) -> None:
        """One link step: the FEM's sub-steps along the PLC's displacements, each force
        published into the link (it arrives after the link's delay)."""
        x = self.positions()
        v = tuple((xi - pi) / self.step_full for xi, pi in zip(x, self.prev))
        self.advance(t_s, x, v, result)

    def advance(self, t_s: float, x: tuple, v: tuple, result) -> None:
        """One link step from the displacements ``x`` (full scale) at the velocities ``v``
        (full scale), the sub-steps' forces published as sent at ``t_s`` + (j + 1) h (model
        time). ``exchange`` gives it the PLC's displacements and their backward difference;
        the ADS bridge (bridge/client.py) the same, or, catching up a late read, the link
        steps it missed along the line between the two reads."""
        self.prev = x
        h = self.h_full
        path = self._smooth_path(x, v) if self.smooth else None
        for j in range(self.substeps):
            if path is not None:
                coupled, vel = self._move(*path[j])
            else:
                coupled, vel = self._move(tuple(xi + vi * j * h * self.lead
                                                for xi, vi in zip(x, v)), v)
            try:
                force = self.fem.step(coupled.ravel(), vel.ravel(), self.time_full, h)
            except FEMDivergence as exc:
                self._fault(result, str(exc))
                return
            self.time_full += h
            result.fem_steps += 1
            forces = self._forces(force)
            if not all(math.isfinite(f) for f in forces):
                self._fault(result, "FEM returned a non-finite force")
                return
            self.last = forces
            self.link.publish(self.value(), t_s + (j + 1) * self.h_model)

    def _smooth_path(self, x, v) -> list:
        """(start, velocity) of each sub-step for "smooth": the cubic (Hermite) from where the
        coupled points are, at the velocity they had, to linear's end point x + v n h at the
        velocity v, sampled at the sub-steps: C1 through the link steps, each sub-step moving
        at its chord's velocity."""
        n, h = self.substeps, self.h_full
        span = n * h
        steps = [[] for _ in range(n)]
        for p0, u0, xi, vi in zip(self.path, self.path_v, x, v):
            end = xi + vi * span
            prev = p0
            for j in range(n):
                s = (j + 1) / n
                p = ((2 * s - 3) * s * s + 1) * p0 + ((s - 2) * s + 1) * s * span * u0 \
                    + (3 - 2 * s) * s * s * end + (s - 1) * s * s * span * vi
                steps[j].append((prev, (p - prev) / h))
                prev = p
        self.path, self.path_v = tuple(xi + vi * span for xi, vi in zip(x, v)), tuple(v)
        return [(tuple(a for a, _ in row), tuple(u for _, u in row)) for row in steps]

    def _fault(self, result, text: str) -> None:
        self.active = False
        result.fem_error = text
        self.sym_fault.set(True)  # the PLC trips the rig (its link-fault cause)
