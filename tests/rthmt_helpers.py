import numpy as np

from rthmt_mj.config import build
from rthmt_mj.loop.hybrid import CHANNELS, HybridRun
from rthmt_mj.loop.runs import rthmt_metrics
from rthmt_mj.scenario import Scenario


def hybrid(table: dict):
    """Run a hybrid scenario in memory: (result, columns, metrics)."""
    s = build(Scenario, {"kind": "rthmt", **table})
    result = HybridRun(s).run()
    data = {k: np.asarray(v) for k, v in zip(CHANNELS, zip(*result.rows))}
    metrics, _ = rthmt_metrics(s, result, data)
    return result, data, metrics
