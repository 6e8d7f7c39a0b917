"""The rig's PLC (rthmt_mj/plc/st) and the start-up procedure of thesis appendix E as a
scripted sequence: timed writes of PLC symbols, each waiting for its condition."""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from ..plc.iomap import load_iomap
from ..plc.runtime import PLC

ST_DIR = Path(__file__).resolve().parents[1] / "plc" / "st"

TRIP_CAUSES = {
    1: "left drive set point beyond its software limit",
    2: "right drive set point beyond its software limit",
    3: "left drive position beyond its software limit",
    4: "right drive position beyond its software limit",
    5: "carriage surge beyond +-0.4 m",
    6: "link fault",
    7: "link watchdog: no new force",
    8: "NaN force or surge",
    9: "optical tracking lost",
}


def rig_plc(cycle_s: float = 0.001) -> PLC:
    return PLC.from_files(sorted(ST_DIR.glob("*.st")), ["MAIN"], cycle_s=cycle_s,
                          iomap=load_iomap(ST_DIR / "rig_io.toml"))


@dataclass
class Step:
    time_s: float
    name: str
    writes: dict = field(default_factory=dict)
    wait_for: str | None = None  # a BOOL-valued condition name understood by Sequence
    action: str | None = None  # a hook the loop performs (e.g. 'start_fem')
    done: bool = False


class Sequence:
    """Steps run in order; a step is due at its time once its condition holds."""

    def __init__(self, steps: list[Step]):
        self.steps = steps
        self.log: list[tuple[float, str]] = []

    def due(self, t_s: float, conditions: dict) -> list[Step]:
        out = []
        for step in self.steps:
            if step.done:
                continue
            if t_s + 1e-12 < step.time_s:
                break
            if step.wait_for and not conditions.get(step.wait_for, False):
                break
            step.done = True
            self.log.append((t_s, step.name))
            out.append(step)
        return out

    @property
    def finished(self) -> bool:
        return self.steps[-1].done


def delay_compensation_horizon_s(cfg) -> float:
    """rthmt.delay_compensation_s, or by default the link's own delay: its latency and half
    a FEM sub-step of hold."""
    if cfg.rthmt.delay_compensation_s:
        return cfg.rthmt.delay_compensation_s
    return cfg.link.latency_s + 0.5 * cfg.link.step_s / cfg.link.substeps


def appendix_e(cfg, rthmt) -> Sequence:
    """Drives on, enable, reset/halt; spring-offset calibration against the force rings;
    startRTHMT; runRTHMT; TurnOnWaves (its clock restarts on the edge)."""
    on = {}
    for side in ("1", "2"):
        prog = "DriveCommandsLeft" if side == "1" else "DriveCommandsRight"
        on.update({f"{prog}.bDrive2On{side}": True, f"{prog}.bDrive2Enable{side}": True,
                   f"{prog}.bDrive2RstHalt{side}": True})
    options = {
        "ReadSurgePos.rampstep": rthmt.rampstep_cycles,
        "MAIN.WatchdogCycles": rthmt.watchdog_cycles,
        "SurgeForce.bFrictionComp": rthmt.friction_compensation,
        "SurgeForce.FrictionComp": rthmt.friction_compensation_n,
        "MAIN.bDelayComp": rthmt.delay_compensation,
        "EnvironmentalForcing.fAmp": rthmt.wave_amplitude_counts,
        "EnvironmentalForcing.fPeriod": rthmt.wave_period_s,
        "EnvironmentalForcing.bSeries": rthmt.waves == "series",
    }
    if rthmt.delay_compensation:
        options["MAIN.DelayComp_s"] = delay_compensation_horizon_s(cfg)
    steps = [
        Step(0.0, "options", options),
        Step(rthmt.drives_on_s, "drives on, enable, reset/halt", on),
        Step(rthmt.calibrate_s, "calibrate spring offsets", {"SurgeForce.bCalibrate": True},
             wait_for="drives_following"),
        Step(rthmt.start_s, "startRTHMT", {"GVL.startRHTMT": True}, action="start_fem",
             wait_for="numerical_side_ready"),
        Step(rthmt.run_s, "runRTHMT", {"GVL.runRHTMT": True}, action="release"),
    ]
    if rthmt.waves != "none":
        steps.append(Step(rthmt.waves_s, "TurnOnWaves", {"EnvironmentalForcing.TurnOnWaves": True}))
    return Sequence(steps)
