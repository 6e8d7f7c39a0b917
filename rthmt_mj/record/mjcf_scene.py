"""Any MJCF model in Rerun: each box and cylinder logged once in its body's frame, each moving
body's pose as a transform column, the tendons (springs) as line strips coloured by tension.
Used for the models other than rig.xml (the hull in its basin, the 2-DOF rig), whose rig.xml
scene (rthmt_mj.record.rerun_log) assumes three wagons on one rail."""
from __future__ import annotations

import mujoco
import numpy as np


def _xyzw(wxyz) -> list[float]:
    w, x, y, z = (float(v) for v in wxyz)
    return [x, y, z, w]


class MjcfScene:
    def __init__(self, rr, rec, model: mujoco.MjModel, root: str = "rig"):
        self.rr, self.rec, self.m, self.root = rr, rec, model, root
        self.bodies = [b for b in range(1, model.nbody)]
        self.paths = {b: f"{root}/{model.body(b).name}" for b in self.bodies}
        for g in range(model.ngeom):
            b = int(model.geom_bodyid[g])
            parent = self.paths.get(b, f"{root}/world")
            path = f"{parent}/{model.geom(g).name or f'geom_{g}'}"
            rgba = (np.asarray(model.geom_rgba[g]) * 255).astype(np.uint8)
            quat = [_xyzw(model.geom_quat[g])]
            pos = [list(map(float, model.geom_pos[g]))]
            size = model.geom_size[g]
            if model.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX:
                rec.log(path, rr.Boxes3D(centers=pos, half_sizes=[list(map(float, size))],
                                         quaternions=quat, colors=[rgba],
                                         fill_mode="solid"), static=True)
            elif model.geom_type[g] == mujoco.mjtGeom.mjGEOM_CYLINDER:
                rec.log(path, rr.Cylinders3D(lengths=[2 * float(size[1])], radii=[float(size[0])],
                                             centers=pos, quaternions=quat, colors=[rgba],
                                             fill_mode="solid"), static=True)
        self.tendons = list(range(model.ntendon))
        self._t: list[float] = []
        self._poses: list[tuple[np.ndarray, np.ndarray]] = []
        self._strips: list[list[np.ndarray]] = []
        self._tension: list[np.ndarray] = []

    def sample(self, t_s: float, data: mujoco.MjData) -> None:
        m = self.m
        self._t.append(t_s)
        self._poses.append((data.xpos[self.bodies].copy(), data.xquat[self.bodies].copy()))
        strips = []
        wrap = data.wrap_xpos.reshape(-1, 3)
        for i in self.tendons:
            adr, num = int(data.ten_wrapadr[i]), int(data.ten_wrapnum[i])
            strips.append(wrap[adr:adr + num].copy())
        self._strips.append(strips)
        self._tension.append(m.tendon_stiffness * (data.ten_length - m.tendon_lengthspring[:, 0]))

    def flush(self) -> int:
        n = len(self._t)
        if not n:
            return 0
        rr, rec = self.rr, self.rec
        times = [rr.TimeColumn("time", duration=np.asarray(self._t))]
        for j, b in enumerate(self.bodies):
            pos = np.array([p[0][j] for p in self._poses])
            quat = np.array([p[1][j][[1, 2, 3, 0]] for p in self._poses])  # wxyz -> xyzw
            rec.send_columns(self.paths[b], indexes=times,
                             columns=rr.Transform3D.columns(translation=pos, quaternion=quat))
        if self.tendons:
            k = len(self.tendons)
            ten = np.concatenate(self._tension)
            u = np.clip(ten / 45.0, 0.0, 1.0)
            colours = (np.stack([u, 0.3 * (1 - u), 1 - u], axis=-1) * 255).astype(np.uint8)
            rec.send_columns(f"{self.root}/springs", indexes=times, columns=rr.LineStrips3D.columns(
                strips=[s for frame in self._strips for s in frame], colors=colours,
                radii=np.full(n * k, 0.006)).partition([k] * n))
        self._t, self._poses, self._strips, self._tension = [], [], [], []
        return n
