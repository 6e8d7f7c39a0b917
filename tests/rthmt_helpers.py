import numpy as np

from rthmt_mj.config import build
from rthmt_mj.loop.hybrid import CHANNELS, HybridRun
from rthmt_mj.procedures.rthmt import rthmt_metrics
from rthmt_mj.scenario import Scenario


def hybrid(table: dict):
    """Run a hybrid scenario in memory: (result, columns, metrics)."""
    s = build(Scenario, {"kind": "rthmt", **table})
    result = HybridRun(s).run()
    data = {k: np.asarray(v) for k, v in zip(CHANNELS, zip(*result.rows))}
    metrics, _ = rthmt_metrics(s, result, data)
    return result, data, metrics


def hybrid_file(path, overrides=()):
    """Run a scenario file (with --set overrides) in memory: (result, columns, metrics)."""
    from rthmt_mj.scenario import load_scenario

    s = load_scenario(path, list(overrides))
    result = HybridRun(s).run()
    data = {k: np.asarray(v) for k, v in zip(CHANNELS, zip(*result.rows))}
    metrics, _ = rthmt_metrics(s, result, data)
    return result, data, metrics
