"""A dry-rig test bench: the rig, a stand-in for the PLC's test programs, and the recorder.

The stand-in writes control words and targets as TwinCAT's test programs did (TestRunSine,
a held position, a step); the hand that pulls or tows the carriage is ``rig.external_force_n``.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from ..record.timeseries import TimeSeriesWriter
from ..rig.drive import BIT_ENABLE, BIT_ON, BIT_RUN
from ..rig.rig import Rig
from ..rig.sensors import position_from_counts
from ..scaling import for_scenario
from ..scenario import Scenario

DRIVE_ON = BIT_ON | BIT_ENABLE | BIT_RUN

CHANNELS = {
    "t_s": "f8",
    "surge_m": "f8",  # carriage encoder as ReadSurgePos converts it [C.5]
    "carriage_position_m": "f8",  # rig coordinates (true)
    "carriage_velocity_m_per_s": "f8",
    "lm10_counts": "u4",
    "drive_left_m": "f8",
    "drive_right_m": "f8",
    "target_left_m": "f8",
    "target_right_m": "f8",
    "drive_left_counts": "i4",
    "drive_right_counts": "i4",
    "drive_left_force_n": "f8",
    "drive_right_force_n": "f8",
    "spring_left_n": "f8",
    "spring_right_n": "f8",
    "ring_left_n": "f8",
    "ring_right_n": "f8",
    "external_force_n": "f8",
    "status_left": "u2",
    "status_right": "u2",
    "friction_bound_n": "f8",
    "heave_m": "f8",  # the hull's (0 for the carriage)
    "pitch_rad": "f8",
}


class DryBench:
    def __init__(self, scenario: Scenario, timeseries_dir: Path | None):
        self.scenario = scenario
        self.rng = np.random.default_rng(scenario.seed)
        self.rig = Rig(scenario.rig, scenario.drive, scenario.cycle_s, rng=self.rng,
                       water=scenario.water, scales=for_scenario(scenario), seed=scenario.seed)
        # the %Q* image by the package's signal names: the mooring (left) and environmental
        # (right) drive of its first coupled DOF, as the thesis' test programs drove them
        mdl = self.rig.model
        pkg = self.rig.package
        sig = [pkg.drives[i].signals if i is not None else None
               for i in (mdl.i_left, mdl.i_right)]
        self._sig = sig
        self.cmd = {}
        for x in sig:
            if x is not None:
                self.cmd[x["ctrl_word"]] = DRIVE_ON
                self.cmd[x["target"]] = 0
        self._coupled = pkg.coupled[0]
        self._encoder = self._coupled.encoder
        self.writer = TimeSeriesWriter(timeseries_dir, CHANNELS) if timeseries_dir else None
        self.bit = scenario.drive.position_bit_m
        self.observer = None  # e.g. a RerunLogger
        self._k = 0
        mdl = self.rig.model
        self._home = [float(mdl.model.body_pos[b, 0]) for b in mdl.drawn_bodies()]
        # without a folder (tests, pre-flight) rows stay in memory
        self.rows: list[tuple] | None = [] if timeseries_dir is None else None

    def set_targets(self, left_m: float, right_m: float) -> None:
        for x, value in zip(self._sig, (left_m, right_m)):
            if x is not None:
                self.cmd[x["target"]] = int(round(value / self.bit))

    def _inp(self, inp, side: int, key: str):
        """The %I* value of a drive's signal ``key`` (0: the rig has no such drive/signal)."""
        x = self._sig[side]
        return inp[x[key]] if x is not None and x.get(key) else 0

    def cycle(self) -> None:
        rig = self.rig
        inp = rig.cycle(self.cmd)
        mdl = rig.model
        d = mdl.data
        qp = d.qpos.tolist()
        force = d.actuator_force.tolist()
        tl, tr = rig.spring_tensions_n
        bit = self.bit
        enc = inp[self._encoder]
        left, right = self._sig
        row = (d.time, position_from_counts(enc, self._coupled), qp[mdl.q_carriage],
               float(d.qvel[mdl.dof_carriage]), enc, qp[mdl.q_left], qp[mdl.q_right],
               self.cmd[left["target"]] * bit, self.cmd[right["target"]] * bit,
               self._inp(inp, 0, "position"), self._inp(inp, 1, "position"),
               force[mdl.act_left], force[mdl.act_right], tl, tr,
               self._inp(inp, 0, "ring"), self._inp(inp, 1, "ring"),
               rig.external_force_n, self._inp(inp, 0, "status_word"),
               self._inp(inp, 1, "status_word"), rig.stiction.bound_n,
               qp[mdl.q_heave] if mdl.q_heave is not None else 0.0,
               qp[mdl.q_pitch] if mdl.q_pitch is not None else 0.0)
        if self.writer is not None:
            self.writer.append(row)
        else:
            self.rows.append(row)
        if self.observer is not None:
            if self._k == 0 and mdl.hydro is not None:  # the hull: its own model drawn
                self.observer.attach(mdl.model, d)
            self.observer.cycle(self._k, row, None if mdl.hydro is not None else (
                self._home[0] + qp[mdl.q_left], self._home[1] + qp[mdl.q_carriage],
                self._home[2] + qp[mdl.q_right]), (tl, tr))
        self._k += 1

    def run_for(self, seconds: float) -> None:
        for _ in range(int(round(seconds / self.scenario.cycle_s))):
            self.cycle()

    def close(self) -> None:
        if self.writer is not None:
            self.writer.close()
