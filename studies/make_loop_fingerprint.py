"""The loops' summary numbers for short runs, written by the code that runs this script.

Speed work must not change the physics (issue 22): tests/test_loop_fingerprint.py runs the
same short runs and compares with the numbers this script wrote from main's code before the
speed work (2026-12-17, main at c81da55); re-written on 2026-12-17 for the link's sub-step path
(link.substep_prediction = "smooth", a physics change: tests/test_link_substeps.py):

    python -m studies.make_loop_fingerprint              record, print what moved
    python -m studies.make_loop_fingerprint --check [--exact]

Re-recorded on 2026-12-22 with main's code unchanged on mujoco 4.2.0, numpy 2.4.6, scipy
1.17.1 (what moved: round-off only, as printed by the command).

Re-recorded on 2026-12-22 for issue 32: rthmt_in_water runs the hull package's new defaults
(tracking.chain = "fusion", rthmt.drive_feedforward = true: its surge reaches the FEM through
the fused chain by design); rthmt_regular and rthmt_2dof moved by round-off only (within the
test's tolerance before the re-record).

Each case: the outcome, the FEM step count, and per recorded channel its sum, its sum of
squares, its extremes and its last value over the run's rows.
"""
from __future__ import annotations

import json
import math
import sys

from studies import ROOT
from tests.reference.regression import SIGNAL_REL, max_step

from rthmt_mj.shipped import SCENARIOS_DIR
OUT = ROOT / "tests" / "reference" / "loop_fingerprint.json"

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
    s = load_scenario(SCENARIOS_DIR / file, overrides)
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
            "last": vals[-1] if math.isfinite(vals[-1]) else None, "max_step": max_step(vals),
            "non_finite": len(vals) - len(finite)}
    return out


def compare(got: dict, ref: dict, exact: bool = False) -> list:
    """(channel, statistic, recorded, new) of every number that moved: counts exactly; an
    extreme or the last value within the channel's largest change in one cycle plus 1e-6 of
    its range, its mean (sum / rows) so too, its mean square within twice that times its
    scale (tests/reference/regression.py); or ``exact``: to the bit."""
    bad = [(k, "", ref[k], got[k]) for k in ("outcome", "fem_steps", "rows") if got[k] != ref[k]]
    rows = ref["rows"]
    for channel, stats in ref["channels"].items():
        scale = max(abs(stats["min"]), abs(stats["max"]), 1e-12)
        delta = stats.get("max_step", 0.0) + SIGNAL_REL * scale
        for key, value in stats.items():
            new = got["channels"][channel][key]
            if value is None or new is None or key in ("non_finite", "max_step"):
                if key != "max_step" and new != value:
                    bad.append((channel, key, value, new))
                continue
            tol = {"sum": delta * rows, "sum_sq": 2.0 * scale * delta * rows}.get(key, delta)
            if exact and new != value or not math.isclose(new, value, rel_tol=0.0, abs_tol=tol):
                bad.append((channel, key, value, new))
    return bad


def main(argv: list[str]) -> int:
    import rthmt_mj

    check, exact = "--check" in argv, "--exact" in argv
    print("code:", rthmt_mj.__file__, file=sys.stderr)
    ref = json.loads(OUT.read_text()) if OUT.exists() else {}
    data, moved = {}, 0
    for name in CASES:
        data[name] = fingerprint(name)
        lines = compare(data[name], ref[name], exact or not check) if name in ref else ["new"]
        moved += bool(lines)
        print(f"{name}: " + ("unchanged" if not lines else f"{len(lines)} number(s) "
                             f"{'differ' if check else 'moved'}"))
        for line in lines:
            print("  ", line)
    if not check:
        OUT.write_text(json.dumps(data, indent=1) + "\n")
        print(f"wrote {OUT}")
    return 1 if check and moved else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
