"""Rigid bodies of a MoorDyn deck (BODIES section) whose points move with them.

A body's 6 degrees of freedom are MoorDyn's: position of its reference point (m) and roll,
pitch, yaw (rad in the state, degrees in the deck). The rotation from body to global frame is
R = Rz(yaw) Ry(pitch) Rx(roll), MoorDyn's convention; a body point at r (body frame) is at
x + R r, with velocity v + w x (R r), where the angular velocity w is taken as the rates of
(roll, pitch, yaw) [assumption: exact for one axis at a time and to first order in the angles,
as MoorDyn's coupling treats a body's rates]. The lines' forces on the points reduce to a force
and a moment about the reference point: F = sum f_i, M = sum (R r_i) x f_i.
"""
from __future__ import annotations

import math

import numpy as np

from .deck import DeckError


def rotation(roll: float, pitch: float, yaw: float) -> np.ndarray:
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    rz = np.array([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]])
    ry = np.array([[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]])
    rx = np.array([[1.0, 0.0, 0.0], [0.0, cr, -sr], [0.0, sr, cr]])
    return rz @ ry @ rx


def point_kinematics(q6, qd6, relative_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Global positions and velocities (n, 3) of body points at ``relative_m`` (n, 3)."""
    q6 = np.asarray(q6, float)
    qd6 = np.asarray(qd6, float)
    arm = relative_m @ rotation(*q6[3:6]).T
    return q6[:3] + arm, qd6[:3] + np.cross(qd6[3:6], arm)


def reduce_forces(q6, relative_m: np.ndarray, forces: np.ndarray) -> np.ndarray:
    """Force (3) and moment about the reference point (3) of point forces (n, 3)."""
    arm = relative_m @ rotation(*np.asarray(q6, float)[3:6]).T
    return np.concatenate([forces.sum(axis=0), np.cross(arm, forces).sum(axis=0)])


class BodyCoupling:
    """The coupled-DOF view of a MooringSystem (mixed into it): coupled bodies (6 DOF each),
    then the coupled points on no body, MoorDyn's order."""

    def _setup_bodies(self) -> None:
        """Coupled bodies of the deck (6 DOF each), then the coupled points on no body: the
        coupled degrees of freedom in MoorDyn's order."""
        deck, cp = self.deck, self.mesh.coupled_points
        self.bodies = []
        for bid, body in deck.bodies.items():
            if body.kind != "coupled":
                continue
            idx = [k for k, pid in enumerate(cp) if deck.points[pid].body == bid]
            if not idx:
                raise DeckError(deck.path, body.source_line, f"body {bid} has no points with lines")
            rel = np.array([deck.points[cp[k]].relative_m for k in idx])
            self.bodies.append((bid, np.array(body.r6), idx, rel))
        on_body = {k for _, _, idx, _ in self.bodies for k in idx}
        self.loose_points = [k for k in range(len(cp)) if k not in on_body]

    @property
    def n_dof(self) -> int:
        return 6 * len(self.bodies) + 3 * len(self.loose_points)

    @property
    def dof_x0(self) -> np.ndarray:
        x0 = self.coupled_x0.reshape(-1, 3)
        return np.concatenate([r6 for _, r6, _, _ in self.bodies]
                              + [x0[k] for k in self.loose_points]) if self.n_dof else np.zeros(0)

    def points_from_dof(self, q, qd=None) -> tuple[np.ndarray, np.ndarray]:
        """Coupled point positions and velocities (3 per point) from the coupled DOFs."""
        q = np.asarray(q, float)
        qd = np.zeros_like(q) if qd is None else np.asarray(qd, float)
        if q.size != self.n_dof:
            raise ValueError(f"expected {self.n_dof} coupled degrees of freedom, got {q.size}")
        x = np.zeros((self.n_coupled, 3))
        v = np.zeros((self.n_coupled, 3))
        j = 0
        for _, _, idx, rel in self.bodies:
            x[idx], v[idx] = point_kinematics(q[j:j + 6], qd[j:j + 6], rel)
            j += 6
        for k in self.loose_points:
            x[k], v[k] = q[j:j + 3], qd[j:j + 3]
            j += 3
        return x.ravel(), v.ravel()

    def dof_forces(self, q=None) -> np.ndarray:
        """Line forces on the coupled DOFs: force and moment (about the reference point) per
        body, force per loose coupled point."""
        f = self.coupled_forces().reshape(-1, 3)
        q = self.dof_x0 if q is None else np.asarray(q, float)
        out, j = [], 0
        for _, _, idx, rel in self.bodies:
            out.append(reduce_forces(q[j:j + 6], rel, f[idx]))
            j += 6
        out += [f[k] for k in self.loose_points]
        return np.concatenate(out) if out else np.zeros(0)

    def initialize_dof(self, q=None) -> np.ndarray:
        q = self.dof_x0 if q is None else np.asarray(q, float)
        self.initialize(self.points_from_dof(q)[0])
        return self.dof_forces(q)

    def step_dof(self, q, qd, t: float, dt: float) -> np.ndarray:
        """``step`` for the coupled DOFs, MoorDyn's convention (q at t, rates qd over the step):
        the points end the step exactly where the body is at q + qd dt."""
        q, qd = np.asarray(q, float), np.asarray(qd, float)
        x_end, v = self.points_from_dof(q + qd * dt, qd)
        self.step(x_end - v * dt, v, t, dt)
        return self.dof_forces(q + qd * dt)

