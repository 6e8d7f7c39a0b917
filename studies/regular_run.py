"""The shipped regular-wave RTHMT run (rthmt_regular, the thesis' RTHMT drive tuning): the
criteria J1-J5 (docs/reference/criteria.md), J1's parts along the chain, the mooring drive's
lag behind its set point during RTHMT (the thesis' fig. 8.7), the link's holds, and the
run's report picture for the tour."""
from __future__ import annotations

from pathlib import Path

from studies._common import fmt, run_shipped, table

SCENARIO = "rthmt_regular"
# the rings: HBM MX840, 4th-order Bessel at 20 Hz, sampled at 100 Hz [6.2.7]
RING_ORDER, RING_CUTOFF_HZ, RING_SAMPLE_HZ = 4, 20.0, 100.0
# what the hand count does not resolve: a PLC cycle
HAND_COUNT_MARGIN_MS = 1.0


def link_hand_count_ms(s) -> float:
    """J1's link part by hand from the link's configuration (not its code): the surge MAIN
    sends is a cycle old (1 ms), the latency, rounded up to the next cycle (+0.5 ms for the
    +-1 ms jitter), a value held 0-3 cycles until the next (1.5 ms), a row's time the end of
    its cycle while the scan used the force at its start (1 ms)."""
    return 1.0 + s.link.latency_s * 1e3 + 0.5 + 1.5 + 1.0


def ring_delay_ms(frequency_hz: float) -> float:
    """The rings' phase delay at ``frequency_hz``: the analog Bessel filter's (scipy's design,
    magnitude-normalized as the MX840's) plus half a sample of the 100 Hz hold."""
    import math

    import numpy as np
    from scipy import signal

    b, a = signal.bessel(RING_ORDER, 2 * math.pi * RING_CUTOFF_HZ, btype="low", analog=True,
                         norm="mag")
    w = 2 * math.pi * frequency_hz
    _, h = signal.freqs(b, a, [w])
    return float(-np.angle(h[0]) / w * 1e3 + 0.5e3 / RING_SAMPLE_HZ)


def j1_bounds_ms(s) -> tuple[float, float]:
    """J1 by hand: at least the link's part (neither the drive nor the rings can lead a sine
    that the springs concept tracks), at most the link, the drive's first-order lag 1/Kv
    and the rings' full delay (SurgeForce mixes the filtered ring with an unfiltered term,
    which can only shorten the rings' part), each within a PLC cycle."""
    kv, _ = s.drive.resolved()
    link = link_hand_count_ms(s)
    ring = ring_delay_ms(1.0 / s.rthmt.wave_period_s)
    return link - HAND_COUNT_MARGIN_MS, link + 1e3 / kv + ring + HAND_COUNT_MARGIN_MS


def run(out_dir: Path) -> dict:
    from rthmt_mj.scenario import load_scenario
    from rthmt_mj.shipped import SCENARIOS_DIR

    s = load_scenario(SCENARIOS_DIR / f"{SCENARIO}.toml", [])
    summary = run_shipped(SCENARIO, out_dir=out_dir, report=True)
    m = summary["metrics"]
    parts = m.get("lag_parts_ms") or {}
    values = {"outcome": summary["outcome"],
              **{k: m.get(k) for k in ("J1_ms", "J2_pct", "J3_pct", "J4_pct", "J5_pct",
                                       "drive_lag_ms")},
              "lag_parts_ms": parts, "link_hold_ms": m.get("link_hold_ms"),
              "link_hand_count_ms": link_hand_count_ms(s), "j1_bounds_ms": j1_bounds_ms(s)}
    criteria = table(["outcome", "J1 ms", "J2 %", "J3 %", "J4 %", "J5 %"],
                     [[summary["outcome"], fmt(m.get("J1_ms")), fmt(m.get("J2_pct")),
                       fmt(m.get("J3_pct")), fmt(m.get("J4_pct")), fmt(m.get("J5_pct"))]])
    chain = table(["desired -> command (link, FEM) ms", "command -> springs (mooring drive) ms",
                   "springs -> rings (ring filter, 100 Hz) ms", "J1 ms"],
                  [[fmt(parts.get("desired_to_command")), fmt(parts.get("command_to_spring")),
                    fmt(parts.get("spring_to_ring")), fmt(m.get("J1_ms"))]])
    hold = m.get("link_hold_ms") or {}
    return {"values": values,
            "render": {"criteria": criteria, "chain": chain,
                       "drive_lag": f"{fmt(m.get('drive_lag_ms'))} ms",
                       "link_hold": f"{fmt(hold.get('mean'))} ms (from {fmt(hold.get('min'), 0)} "
                                    f"to {fmt(hold.get('max'), 0)} ms)"}}
