"""Speed benchmarks (not timed tests): numbers for the README, measured as ratios in one run."""
from __future__ import annotations

import time

from .config import build
from .experiments.harness import Bench
from .scenario import Scenario


def bench_rig(args) -> dict:
    """Dry rig: drives holding, carriage decaying; physics at its 0.5 ms step, 1 ms cycle.
    Reports simulated seconds per wall second for the rig alone and with the recorder."""
    seconds = args.seconds
    out = {}
    for label, record in (("rig_only", False), ("rig_with_recorder", True)):
        import tempfile
        from pathlib import Path

        with tempfile.TemporaryDirectory() as tmp:
            scenario = build(Scenario, {"kind": "decay", "duration_s": seconds})
            bench = Bench(scenario, Path(tmp) / "ts" if record else None)
            bench.rig.place_carriage(0.25)
            n = int(round(seconds / scenario.cycle_s))
            if record:
                cycle = bench.cycle
            else:
                rig, cmd = bench.rig, bench.cmd

                def cycle():
                    rig.cycle(cmd)
            t0 = time.perf_counter()
            for _ in range(n):
                cycle()
            wall = time.perf_counter() - t0
            bench.close()
        out[f"{label}_real_time_factor"] = round(seconds / wall, 1)
        out[f"{label}_us_per_cycle"] = round(wall / n * 1e6, 2)
    out["physics_step_s"] = scenario.rig.physics_step_s
    out["cycle_s"] = scenario.cycle_s
    return out


BENCHES = {"rig": bench_rig}
