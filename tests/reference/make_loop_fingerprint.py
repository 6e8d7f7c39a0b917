"""The loops' summary numbers for short runs, written by the code that runs this script.

Speed work must not change the physics (issue 22): tests/test_loop_fingerprint.py runs the
same short runs and compares with the numbers this script wrote from main's code before the
speed work (2026-12-17, main at c81da55); re-written on 2026-12-17 for the link's sub-step path
(link.substep_prediction = "smooth", a physics change: tests/test_link_substeps.py):

    PYTHONPATH=/work/main python tests/reference/make_loop_fingerprint.py

Each case: the outcome, the FEM step count, and per recorded channel its sum, its sum of
squares, its extremes and its last value over the run's rows.
"""
from __future__ import annotations

import json
import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
OUT = Path(__file__).with_name("loop_fingerprint.json")

CASES = {
    "rthmt_regular": ("rthmt_regular.toml", ["duration_s=4.0"]),
    "rthmt_in_water": ("rthmt_in_water.toml", ["duration_s=3.0"]),
    # the carriage main's scenario had when the numbers were written (the shipped one is
    # 120 kg since 2026-12-17: the loop's physics is what this compares, not the scenario)
    "rthmt_2dof": ("rthmt_2dof.toml", ["duration_s=3.0", "fem.elements_per_line=20",
                                       "rig.carriage_mass_kg=40"]),
}


def fingerprint(name: str) -> dict:
    from rthmt_mj.scenario import load_scenario

    file, overrides = CASES[name]
    s = load_scenario(ROOT / "scenarios" / file, overrides)
    from rthmt_mj.loop.hybrid import HybridRun

    run = HybridRun(s)  # one loop for every package, N coupled DOFs (issue 16)
    channels = run.channels
    result = run.run()
    columns = list(zip(*result.rows))
    out = {"outcome": result.outcome, "fem_steps": result.fem_steps, "rows": len(result.rows),
           "channels": {}}
    for key, col in zip(channels, columns):
        vals = [float(v) for v in col]
        finite = [v for v in vals if math.isfinite(v)]
        out["channels"][key] = {
            "sum": math.fsum(finite), "sum_sq": math.fsum(v * v for v in finite),
            "min": min(finite, default=0.0), "max": max(finite, default=0.0),
            "last": vals[-1] if math.isfinite(vals[-1]) else None,
            "non_finite": len(vals) - len(finite)}
    return out


if __name__ == "__main__":
    import rthmt_mj

    print("code:", rthmt_mj.__file__, file=sys.stderr)
    data = {name: fingerprint(name) for name in CASES}
    OUT.write_text(json.dumps(data, indent=1) + "\n")
    print(f"wrote {OUT}")
