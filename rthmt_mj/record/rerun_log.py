"""Rerun recording of a run: the rig in 3D, the mooring lines at full scale, the time series.

Logging must not slow the loop: time series are buffered in the loop (decimated to
``series_hz``) and sent as columns in blocks; the 3D scene is logged at ``scene_hz``. The
full 1 ms series stays in the run's Parquet parts.
"""
from __future__ import annotations

import numpy as np

SERIES = {  # channel -> (entity, label)
    "surge_m": ("series/surge/carriage", "surge [m]"),
    "force_command_n": ("series/force/fem_command", "FEM force, model scale [N]"),
    "ring_mooring_n": ("series/force/springs_rings", "spring force, rings [N]"),
    "force_achieved_n": ("series/force/springs_true", "spring force, true [N]"),
    "target_left_m": ("series/drive/mooring_set_point", "mooring drive (left) set point [m]"),
    "drive_left_m": ("series/drive/mooring_actual", "mooring drive (left) actual [m]"),
    "target_right_m": ("series/drive/environment_set_point",
                       "environmental drive (right) set point [m]"),
    "drive_right_m": ("series/drive/environment_actual",
                      "environmental drive (right) actual [m]"),
    "link_delay_ms": ("series/link/delay_ms", "link delay [ms]"),
    "spring_left_n": ("series/force/spring_left", "left spring [N]"),
    "spring_right_n": ("series/force/spring_right", "right spring [N]"),
    "external_force_n": ("series/force/hand", "hand / tow force [N]"),
    # the 2-DOF rig (rthmt_mj.loop.rows: the N-DOF layout with N = 2)
    "sway_m": ("series/surge/sway", "sway [m]"),
    "force_command_x_n": ("series/force/fem_command_x", "FEM force x, model scale [N]"),
    "force_command_y_n": ("series/force/fem_command_y", "FEM force y, model scale [N]"),
    "force_achieved_x_n": ("series/force/springs_x", "springs x [N]"),
    "force_achieved_y_n": ("series/force/springs_y", "springs y [N]"),
    "drive_front_m": ("series/drive/sway_mooring_actual", "sway mooring drive (front) [m]"),
    "drive_back_m": ("series/drive/sway_environment_actual", "sway environmental drive (back) [m]"),
}


def _tension_colour(t: np.ndarray, t_max: float) -> np.ndarray:
    u = np.clip(t / max(t_max, 1e-9), 0.0, 1.0)
    return (np.stack([u, 0.3 * (1 - u), 1 - u], axis=-1) * 255).astype(np.uint8)


class RerunLogger:
    def __init__(self, channels: list[str], name: str, save_path=None, spawn: bool = False,
                 connect: str | None = None, cycle_s: float = 0.001, series_hz: float = 200.0,
                 scene_hz: float = 50.0, mooring_hz: float = 25.0, block_s: float = 1.0):
        import rerun as rr
        import rerun.blueprint as rrb

        self.rr = rr
        self.rec = rr.RecordingStream("rthmt_mj", recording_id=None)
        if save_path is not None:
            self.rec.save(str(save_path))
        if spawn:
            self.rec.spawn()
        if connect:
            self.rec.connect_grpc(connect)
        self.channels = channels
        self.index = {c: i for i, c in enumerate(channels)}
        self.series = [(self.index[c], ent) for c, (ent, _) in SERIES.items() if c in self.index]
        self.every = max(1, int(round(1 / (series_hz * cycle_s))))
        self.scene_every = max(1, int(round(1 / (scene_hz * cycle_s))))
        self.mooring_every = max(1, int(round(1 / (mooring_hz * cycle_s))))
        self.block = max(1, int(round(block_s / (cycle_s * self.every))))
        self._t: list[float] = []
        self._v: list[list[float]] = [[] for _ in self.series]
        self._scene_t: list[float] = []
        self._scene: list = []
        self._moor_t: list[float] = []
        self._moor: list = []
        self.counts = {ent: 0 for _, ent in self.series}
        self.rec.send_blueprint(rrb.Blueprint(
            rrb.Horizontal(
                rrb.Vertical(rrb.Spatial3DView(origin="rig", name="rig (model scale)"),
                             rrb.Spatial3DView(origin="mooring", name="mooring lines (full scale)"),
                             rrb.TextLogView(origin="events", name="events")),
                rrb.Vertical(rrb.TimeSeriesView(origin="series/surge", name="surge"),
                             rrb.TimeSeriesView(origin="series/force", name="forces"),
                             rrb.TimeSeriesView(origin="series/drive", name="drives"),
                             rrb.TimeSeriesView(origin="series/link", name="link delay"))),
            collapse_panels=True))
        for _col, ent in self.series:
            label = next(lbl for _c, (e, lbl) in SERIES.items() if e == ent)
            self.rec.log(ent, rr.SeriesLines(names=label), static=True)
        self._static_rig()
        self.trips = 0
        self.scene = None  # an MjcfScene, for models other than rig.xml (attach)
        self._data = None

    def attach(self, model, data) -> None:
        """Draw this MuJoCo model (the hull in its basin, the 2-DOF rig) from its bodies'
        poses instead of rig.xml's three wagons."""
        from .mjcf_scene import MjcfScene

        self.rec.log("rig/rail", self.rr.Clear(recursive=False), static=True)
        self.rec.log("rig/end_stops", self.rr.Clear(recursive=False), static=True)
        self.scene = MjcfScene(self.rr, self.rec, model, root="rig/model")
        self._data = data

    def _static_rig(self):
        rr = self.rr
        self.rec.log("rig/rail", rr.Boxes3D(centers=[[0, 0, -0.05]], half_sizes=[[1.5, 0.03, 0.02]],
                                            colors=[[128, 128, 140]]), static=True)
        self.rec.log("rig/end_stops", rr.Boxes3D(centers=[[-1.52, 0, 0], [1.52, 0, 0]],
                                                 half_sizes=[[0.02, 0.05, 0.05]] * 2,
                                                 colors=[[180, 30, 30]] * 2), static=True)

    def seabed(self, depth_m: float, extent_m: float) -> None:
        self.rec.log("mooring/seabed", self.rr.Boxes3D(
            centers=[[0, 0, -depth_m - 0.5]], half_sizes=[[extent_m, extent_m, 0.5]],
            colors=[[150, 120, 80, 80]]), static=True)

    def cycle(self, k: int, row: tuple, rig_positions=None, spring_tensions=None,
              mooring=None) -> None:
        """Called every PLC cycle with the recorder's row; decimates and buffers itself (the
        3D scene too: one rr.log per sample would cost ~75 us in the loop)."""
        if k % self.every == 0:
            self._t.append(row[0])
            for buf, (col, _) in zip(self._v, self.series):
                buf.append(row[col])
        if self.scene is not None and k % self.scene_every == 0:
            self.scene.sample(row[0], self._data)
        elif rig_positions is not None and k % self.scene_every == 0:
            self._scene_t.append(row[0])
            self._scene.append((rig_positions, spring_tensions))
        if mooring is not None and k % self.mooring_every == 0:
            lines, tensions, t_max = mooring()
            self._moor_t.append(row[0])
            self._moor.append(([ln.copy() for ln in lines], [t.copy() for t in tensions], t_max))
        if len(self._t) >= self.block:
            self.flush()

    def _send_scene(self):
        rr, rec = self.rr, self.rec
        n = len(self._scene_t)
        if not n:
            return
        times = [rr.TimeColumn("time", duration=np.asarray(self._scene_t))]
        pos = np.array([p for p, _ in self._scene])  # (n, 3)
        centers = np.zeros((n, 3, 3))
        centers[:, :, 0] = pos
        half = np.tile(np.array([[0.1, 0.06, 0.03], [0.1, 0.08, 0.04], [0.1, 0.06, 0.03]]), (n, 1))
        colours = np.tile(np.array([[30, 80, 200], [230, 130, 30], [30, 150, 80]], np.uint8), (n, 1))
        rec.send_columns("rig/wagons", indexes=times, columns=rr.Boxes3D.columns(
            centers=centers.reshape(-1, 3), half_sizes=half, colors=colours).partition([3] * n))
        strips = []
        for left, carriage, right in pos:
            strips.append([[left + 0.1, 0, 0.04], [carriage - 0.1, 0, 0.04]])
            strips.append([[carriage + 0.1, 0, 0.04], [right - 0.1, 0, 0.04]])
        ten = np.array([t for _, t in self._scene]).reshape(-1)
        rec.send_columns("rig/springs", indexes=times, columns=rr.LineStrips3D.columns(
            strips=strips, colors=_tension_colour(ten, 45.0), radii=np.full(2 * n, 0.006)
        ).partition([2] * n))
        self.counts["/rig/wagons"] = self.counts.get("/rig/wagons", 0) + n
        self._scene_t, self._scene = [], []

    def _send_mooring(self):
        rr, rec = self.rr, self.rec
        n = len(self._moor_t)
        if not n:
            return
        times = [rr.TimeColumn("time", duration=np.asarray(self._moor_t))]
        for i in range(len(self._moor[0][0])):
            nodes = [m[0][i] for m in self._moor]
            ten = np.concatenate([m[1][i] for m in self._moor])
            t_max = self._moor[0][2]
            rec.send_columns(f"mooring/line_{i + 1}", indexes=times, columns=rr.Points3D.columns(
                positions=np.concatenate(nodes), colors=_tension_colour(ten, t_max),
                radii=np.full(len(ten), 2.0)).partition([len(x) for x in nodes]))
        self._moor_t, self._moor = [], []

    def event(self, t: float, text: str) -> None:
        self.rec.set_time("time", duration=t)
        self.rec.log("events/trip", self.rr.TextLog(text, level=self.rr.TextLogLevel.WARN))
        self.trips += 1

    def flush(self) -> None:
        if self.scene is not None:
            n = self.scene.flush()
            self.counts["/rig/model"] = self.counts.get("/rig/model", 0) + n
        self._send_scene()
        self._send_mooring()
        if not self._t:
            return
        rr = self.rr
        times = rr.TimeColumn("time", duration=np.asarray(self._t))
        for buf, (_, ent) in zip(self._v, self.series):
            self.rec.send_columns(ent, indexes=[times], columns=rr.Scalars.columns(scalars=np.asarray(buf, float)))
            self.counts[ent] += len(buf)
        self._t = []
        self._v = [[] for _ in self.series]

    def close(self) -> None:
        self.flush()
        self.rec.flush()
        self.rec.disconnect()
