"""The loop's cost table (rthmt_mj/profile.py): the instrumented run is the same run
(same rows), every part is counted where it runs, and the parts add up to the wall."""
import time
from pathlib import Path

from rthmt_mj import profile
from rthmt_mj.loop.hybrid import HybridRun
from rthmt_mj.scenario import load_scenario

SCENARIO = Path(__file__).resolve().parents[1] / "rthmt_mj" / "scenarios" / "rthmt_regular.toml"


def test_profile_counts_each_part_and_keeps_the_run():
    s = load_scenario(SCENARIO, ["duration_s=2.5"])
    plain = HybridRun(s).run()
    run = HybridRun(s)
    prof = profile.instrument(run)
    t0 = time.perf_counter()
    result = run.run()
    wall = time.perf_counter() - t0
    assert result.rows == plain.rows  # the wrappers change nothing but the time
    assert result.fem_steps > 0
    cycles = len(result.rows)
    table = profile.table(prof, wall, cycles, result.fem_steps)
    parts = table["parts"]
    assert parts["FEM"]["calls"] == result.fem_steps
    assert parts["rig physics"]["calls"] == parts["sensors"]["calls"] == cycles
    assert parts["PLC scan"]["calls"] == cycles  # one task program, MAIN
    assert parts["PLC image"]["calls"] == 2 * cycles  # write_inputs and scan
    assert "observer" not in parts and "water loads" not in parts  # no viewer, no hull
    total = sum(p["us_per_cycle"] for p in parts.values())
    assert abs(total - table["us_per_cycle"]) < 0.01 * table["us_per_cycle"] + 0.1
    assert all(p["us_per_cycle"] > 0 for p in parts.values())
    assert "FEM" in profile.format_table(table)
