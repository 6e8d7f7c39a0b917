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
