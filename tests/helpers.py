"""Run dry-rig experiments in memory for the tests."""
from rthmt_mj.config import build
from rthmt_mj.procedures import PROCEDURES
from rthmt_mj.procedures.dry_bench import DryBench
from rthmt_mj.scenario import Scenario


def run_kind(kind: str, **table) -> tuple[dict, DryBench]:
    scenario = build(Scenario, {"kind": kind, **table})
    bench = DryBench(scenario, None)
    return PROCEDURES[kind].run(bench, None), bench
