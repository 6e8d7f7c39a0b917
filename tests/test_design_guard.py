"""The design check never says pass where the twin runs away: at 0.8 times the twin's own
critical carriage mass (the stability_map study's bisection, recomputed when stale, never
typed), at each link latency of the map, `rthmt design`'s floater-mass line is not "pass"
(issue 29). 0.8 [choice]: the twin's bracket is a quarter kilogram wide, so 0.8 of its mass is
unstable on the twin by a margin the bisection resolves at every latency."""
from __future__ import annotations


from rthmt_mj.design.check import PASS, design_check
from rthmt_mj.scenario import load_scenario
from rthmt_mj.shipped import SCENARIOS_DIR
from tests.test_rthmt_loop import _twin_stability_map

UNSTABLE_FRACTION = 0.8


def _cases():
    return [(c["latency_s"], c["twin_critical_mass_kg"])
            for c in _twin_stability_map()["critical_mass"] if c["twin_critical_mass_kg"]]


def test_the_design_check_never_passes_a_floater_the_twin_runs_away_with():
    cases = _cases()
    assert len(cases) >= 3  # the map has its boundary at most latencies
    for latency, twin_kg in cases:
        mass = UNSTABLE_FRACTION * twin_kg
        s = load_scenario(SCENARIOS_DIR / "stability_map.toml",
                          [f"rig.carriage_mass_kg={mass}", f"link.latency_s={latency}"])
        line = next(ln for ln in design_check(s)["lines"]
                    if ln["quantity"].startswith("floater mass / critical mass"))
        assert line["status"] != PASS, (latency, mass, line)
