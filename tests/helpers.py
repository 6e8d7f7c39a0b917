"""Run dry-rig experiments in memory for the tests."""
from rthmt_mj.config import build
from rthmt_mj.experiments.dry import RUNNERS
from rthmt_mj.experiments.harness import Bench
from rthmt_mj.scenario import Scenario


def run_kind(kind: str, **table) -> tuple[dict, Bench]:
    scenario = build(Scenario, {"kind": kind, **table})
    bench = Bench(scenario, None)
    return RUNNERS[kind](bench, None), bench
