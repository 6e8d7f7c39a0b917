"""The hull's members as the MJCF draws them: vertical cylinders ``column_*`` and boxes
``pontoon_*`` of the body ``hull``. rthmt_mj.water.hydro computes the loads on them, so the
geometry has one source, rthmt_mj/rigs/hull/model/hull_in_water.xml.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from ..errors import RthmtError
from .params import WaterConfig


class HullModelError(RthmtError):
    pass


@dataclass(frozen=True)
class Members:
    """Arrays over the members (body frame of the hull, its origin on the still-water line).
    Columns are vertical cylinders from ``bottom`` to ``top``; a pontoon's ``bottom``/``top``
    are the centres of its lower and upper faces. ``volume`` is the whole member's."""
    names: tuple
    is_column: np.ndarray
    bottom: np.ndarray  # (M, 3)
    top: np.ndarray  # (M, 3)
    volume_m3: np.ndarray
    ca_x: np.ndarray  # added mass coefficient along x, on the submerged volume
    ca_z: np.ndarray
    drag_area_x_m2: np.ndarray  # projected area normal to x, whole member
    drag_area_z_m2: np.ndarray
    cd_x: np.ndarray
    cd_z: np.ndarray
    waterplane_m2: np.ndarray  # cross-section a column cuts the surface with (0: pontoon)
    beam_m: float  # y-extent of the hull: the width the slow drift acts on

    def submerged_fraction(self, z_bottom: np.ndarray, z_top: np.ndarray) -> np.ndarray:
        """Fraction of each member below z = 0, by the heights of its end centres."""
        return np.clip(-z_bottom / (z_top - z_bottom), 0.0, 1.0)

    def design(self):
        """(displaced volume m3, waterplane area m2) floating level with the origin on the
        still-water line."""
        f = self.submerged_fraction(self.bottom[:, 2], self.top[:, 2])
        volume = float((self.volume_m3 * f).sum())
        radius2 = self.volume_m3 / (math.pi * (self.top[:, 2] - self.bottom[:, 2]))
        cut = self.is_column & (f > 0) & (f < 1)
        return volume, float((math.pi * radius2[cut]).sum())


def read_members(model: mujoco.MjModel, body: str, water: WaterConfig) -> Members:
    b = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, body)
    if b < 0:
        raise HullModelError(f"the model has no body {body!r}")
    rows = []
    y_extent = 0.0
    for g in range(model.ngeom):
        if model.geom_bodyid[g] != b:
            continue
        name = mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_GEOM, g) or f"geom {g}"
        pos = np.array(model.geom_pos[g], dtype=float)
        size = np.array(model.geom_size[g], dtype=float)
        if not np.allclose(model.geom_quat[g], [1, 0, 0, 0]):
            raise HullModelError(f"hull member {name}: rotated members are not supported")
        if name.startswith("column_"):
            if model.geom_type[g] != mujoco.mjtGeom.mjGEOM_CYLINDER:
                raise HullModelError(f"{name}: a column must be a cylinder")
            r, half = size[0], size[1]
            rows.append((name, True, pos - [0, 0, half], pos + [0, 0, half],
                         math.pi * r * r * 2 * half, water.column_ca, 0.0,
                         2 * r * 2 * half, 0.0, water.column_cd, 0.0, math.pi * r * r))
            y_extent = max(y_extent, abs(pos[1]) + r)
        elif name.startswith("pontoon_"):
            if model.geom_type[g] != mujoco.mjtGeom.mjGEOM_BOX:
                raise HullModelError(f"{name}: a pontoon must be a box")
            hx, hy, hz = size
            broadside = hy > hx  # runs along y: its side faces the x flow
            rows.append((name, False, pos - [0, 0, hz], pos + [0, 0, hz], 8 * hx * hy * hz,
                         water.pontoon_ca_surge if broadside else 0.0, water.pontoon_ca_heave,
                         4 * hy * hz if broadside else 0.0, 4 * hx * hy,
                         water.pontoon_cd_surge if broadside else 0.0, water.pontoon_cd_heave,
                         0.0))
            y_extent = max(y_extent, abs(pos[1]) + hy)
    if not rows:
        raise HullModelError(f"body {body!r} has no column_* or pontoon_* geoms")
    cols = list(zip(*rows))
    arr = [np.array(c, dtype=float) for c in cols[2:]]
    return Members(tuple(cols[0]), np.array(cols[1], dtype=bool), np.vstack(arr[0]).reshape(-1, 3),
                   np.vstack(arr[1]).reshape(-1, 3), *arr[2:], beam_m=2 * y_extent)
