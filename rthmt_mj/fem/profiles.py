"""Line profiles as MoorPy, MoorDyn and OrcaFlex users read them: for each mooring line, the
fairlead and anchor tensions, the touchdown point and the suspended length (full scale, SI).

A node is on the seabed when it is within ``GROUNDED_TOLERANCE_M`` of it [assumption: 5 cm, some
ten times the static penetration of the chains under kBot = 3e6 Pa/m]. The touchdown point is
the last node of the run of grounded nodes that starts at the anchor; the suspended length is
the unstretched length of the elements beyond it (up to one element's length from the true
touchdown on the deck's mesh).
"""
from __future__ import annotations

import numpy as np

from .system import MooringSystem

GROUNDED_TOLERANCE_M = 0.05


def line_profile(ms: MooringSystem, line: int) -> dict:
    X = ms.node_positions(line)  # anchor to fairlead
    chain = ms.mesh.chains[line]
    L0 = ms.mesh.L0[chain.elements]
    if not ms._fairlead_is_last(line):
        L0 = L0[::-1]
    depth = ms.env.depth_m
    grounded = X[:, 2] <= -depth + GROUNDED_TOLERANCE_M
    n_ground = 0
    while n_ground < len(grounded) and grounded[n_ground]:
        n_ground += 1
    # nodes 0 .. n_ground-1 lie on the seabed; elements 0 .. n_ground-2 are grounded
    grounded_length = float(L0[:max(n_ground - 1, 0)].sum())
    touchdown = X[n_ground - 1] if n_ground else X[0]
    return {
        "fairlead_tension_N": float(ms.fairlead_tensions()[line]),
        "anchor_tension_N": float(ms.anchor_tensions()[line]),
        "grounded_length_m": grounded_length,
        "suspended_length_m": float(L0.sum()) - grounded_length,
        "touchdown_from_anchor_m": float(np.linalg.norm(touchdown[:2] - X[0, :2]))
        if n_ground else None,
        "touchdown_xyz_m": touchdown.tolist() if n_ground else None,
        "nodes_xyz_m": X.tolist(),
    }
