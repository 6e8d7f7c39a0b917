"""summary.json as a reader wants it: what happened first, the metrics once, each float to the
digits it means, only the scenario sections the run's kind uses.

    {"outcome": "tripped", "trip_cause": "...", "trip_time_s": 4.304,
     "metrics": {"J2": 0.7926, ...},
     "timing": {"simulated_time_s": ..., "wall_time_s": ...,
                "real_time_factor_whole_run": ..., "real_time_factor_loop": ...,
                "loop_start_s": ..., "loop_wall_s": ...},
     "software_limits_m": {...}, "warnings": [...], "rows": ..., "source": ...,
     "scenario": {"kind": ..., "duration_s": ..., "rig": {...}, ...}}
"""
from __future__ import annotations

import math


# The run's status: at the top of summary.json, not repeated among the metrics.
STATUS_KEYS = ("outcome", "trip_cause", "trip_time_s")

# Significant digits. The times of events (trip_time_s, drives_off_time_s, ...) fall on the
# 0.5 ms physics step: kept to the microsecond. Criteria and physical results are measured on a twin with its own model
# errors (a few per cent): 4 digits. Wall times and speeds vary from run to run: 3 digits.
TIME_RESOLUTION_S = 1e-6
METRIC_DIGITS = 4
WALL_DIGITS = 3


def round_sig(x: float, digits: int) -> float:
    if x == 0 or not math.isfinite(x):
        return x
    return float(f"{x:.{digits}g}")


def _round(value, key: str = "", digits: int = METRIC_DIGITS):
    if isinstance(value, dict):
        return {k: _round(v, k, digits) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_round(v, key, digits) for v in value]
    if isinstance(value, bool) or not isinstance(value, float):
        return value
    if not math.isfinite(value):
        return None
    if key.endswith("_time_s") and not key.startswith("wall"):
        return round_sig(round(value / TIME_RESOLUTION_S) * TIME_RESOLUTION_S, 7)
    return round_sig(value, digits)


def scenario_sections(scenario: dict, sections: tuple = (), in_water: bool = False) -> dict:
    """The scenario's own keys and ``sections`` (those its kind reads; the water's for a rig
    in water)."""
    used = set(sections)
    if in_water:
        used.add("water")
    return {k: v for k, v in scenario.items() if not isinstance(v, dict) or k in used}


def build_summary(scenario: dict, source: str, outcome: str, metrics: dict, *,
                  wall_time_s: float, simulated_time_s: float | None, loop_rtf=None,
                  extra: dict | None = None, sections: tuple = ()) -> dict:
    """The summary of one run, rounded. ``metrics`` as the runner returned them: the status
    keys and the software limits move out of them; ``loop_rtf`` is the real-time factor of
    the 1 ms loop alone (without building the rig, the reference and the writing)."""
    metrics = dict(metrics)
    summary = {"outcome": metrics.pop("outcome", None) or outcome}
    for key in STATUS_KEYS[1:]:
        if key in metrics:
            summary[key] = _round(metrics.pop(key), key)
    limits = metrics.pop("software_limits_m", None)
    metrics.pop("simulated_time_s", None)
    loop_rtf = metrics.pop("loop_real_time_factor", loop_rtf)
    # start-up: seconds from the process start to the 1 ms loop (rthmt_mj/proctime.py), and
    # the loop's own wall time (kind rthmt)
    loop_timing = {k: metrics.pop(k) for k in ("loop_start_s", "loop_start_cpu_s", "loop_wall_s")
                   if k in metrics}
    summary["metrics"] = _round(metrics)
    timing = {"simulated_time_s": simulated_time_s, "wall_time_s": wall_time_s,
              "real_time_factor_whole_run": (simulated_time_s / wall_time_s
                                             if simulated_time_s and wall_time_s > 0 else None)}
    if loop_rtf is not None:
        timing["real_time_factor_loop"] = loop_rtf
    timing.update(loop_timing)
    summary["timing"] = {k: _round(v, k, WALL_DIGITS) if k != "simulated_time_s"
                         else _round(v, k) for k, v in timing.items()}
    if limits:
        summary["software_limits_m"] = _round(limits)
    summary.update(extra or {})
    summary["source"] = source
    summary["scenario"] = scenario_sections(
        scenario, sections, bool(summary.get("rig_package", {}).get("in_water")))
    return summary
