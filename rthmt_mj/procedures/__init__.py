"""Procedures: what a scenario's ``kind`` does with the rig, and how its run is judged. One
registry, ``PROCEDURES`` {kind: Procedure}, replaces every dispatch by kind: `rthmt run`
(rthmt_mj/run.py), `rthmt keys --kind` and the summary's sections read it. A new procedure is
a module here and a line below. Imports the engine (loop), design's linear models, the
scenario and the rooms below them; never run, the CLI, a campaign or the bridge."""
from __future__ import annotations

import importlib
from dataclasses import dataclass

# every kind reads these sections; a floater with hydrodynamics brings its basin, water
ALWAYS = ("rig", "drive")


@dataclass(frozen=True)
class Procedure:
    kind: str
    # the scenario sections it reads (`rthmt keys --kind KIND`, the summary's scenario)
    sections: tuple
    # "module:function": dry procedures run(bench, read) on the dry-rig bench (no PLC,
    # rthmt_mj/procedures/dry_bench.py); loop procedures run(scenario, run_dir, **context)
    # on the hybrid loop (rthmt_mj/loop)
    runner: str
    dry: bool = False

    def run(self, *args, **kwargs):
        module, name = self.runner.split(":")
        return getattr(importlib.import_module(f"{__name__}.{module}"), name)(*args, **kwargs)


_LOOP = ("fem", "link", "rthmt")
PROCEDURES = {p.kind: p for p in (
    Procedure("decay", ("decay",), "dry:run_decay", dry=True),
    Procedure("friction_static", ("friction",), "dry:run_friction_static", dry=True),
    Procedure("friction_kinetic", ("friction",), "dry:run_friction_kinetic", dry=True),
    Procedure("drive_sine", ("sine",), "dry:run_drive_sine", dry=True),
    Procedure("drive_step", ("step",), "dry:run_drive_step", dry=True),
    Procedure("rthmt", _LOOP + ("reference", "scale"), "rthmt:run_rthmt"),
    Procedure("pullout", _LOOP + ("pullout", "scale"), "rthmt:run_pullout"),
    Procedure("stability_map", _LOOP + ("map", "scale"), "rthmt:run_stability_map"),
    Procedure("rthmt_2dof", _LOOP + ("reference", "scale"), "rthmt:run_rthmt"),
    Procedure("load_tracking", ("rthmt", "qualification"), "qualification:run_qualification"),
    Procedure("disturbance_rejection", ("rthmt", "qualification"),
              "qualification:run_qualification"),
)}


def sections_by_kind() -> dict:
    """{kind: the sections it reads, ALWAYS's included}."""
    return {kind: ALWAYS + p.sections for kind, p in PROCEDURES.items()}
