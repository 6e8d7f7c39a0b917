"""The design check never says pass where the twin runs away: at 0.8 times the twin's own
critical floater mass (the bisection of the study stability_map on the thesis rig, of the
study sled_map on the hand-written sled of tests/packages/sled; recomputed when stale, never
typed), at each link latency of the map, `rthmt design`'s floater-mass line is not "pass"
(issue 29). 0.8 [choice]: the twin's bracket is a quarter kilogram wide on the thesis rig
and a kilogram on the sled's 10-80 kg, so 0.8 of its mass is unstable on the twin by a margin
the bisection resolves at every latency. A latency whose bracket is open (unstable at the
map's largest mass) is held at that mass: the design must not pass it either."""
from __future__ import annotations

import pytest

from rthmt_mj.design.check import PASS, design_check
from rthmt_mj.scenario import load_scenario
from rthmt_mj.shipped import SCENARIOS_DIR
from tests.fem_helpers import ROOT

UNSTABLE_FRACTION = 0.8
MAPS = {"stability_map": SCENARIOS_DIR / "stability_map.toml",
        "sled_map": ROOT / "studies" / "sled_map.toml"}


def _study_values(name: str) -> dict:
    """The study's committed result when it matches today's code and inputs, else the study
    run now (slow: stability_map ~2 min, sled_map ~30 min)."""
    from rthmt_mj.study import find, load_result, run_study, stale_reasons

    study = find(name)
    result = load_result(study.name, ROOT)
    if stale_reasons(study, result, ROOT):
        import tempfile
        from pathlib import Path

        with tempfile.TemporaryDirectory() as tmp:
            result = run_study(study, ROOT, Path(tmp))
    return result["values"]


def _cases(name: str) -> list:
    """(latency, a mass the twin runs away with): 0.8 x the critical mass, or the map's
    largest mass where the twin is unstable up to it."""
    out = []
    for c in _study_values(name)["critical_mass"]:
        lo, hi = c["twin_bracket_kg"]
        if c["twin_critical_mass_kg"]:
            out.append((c["latency_s"], UNSTABLE_FRACTION * c["twin_critical_mass_kg"]))
        elif lo is not None and hi is None:  # unstable at the map's largest mass
            out.append((c["latency_s"], lo))
    return out


@pytest.mark.parametrize("name", sorted(MAPS))
def test_the_design_check_never_passes_a_floater_the_twin_runs_away_with(name):
    cases = _cases(name)
    assert len(cases) >= 3  # the map has its boundary at most latencies
    for latency, mass in cases:
        s = load_scenario(MAPS[name], [f"rig.carriage_mass_kg={mass}",
                                       f"link.latency_s={latency}"])
        line = next(ln for ln in design_check(s)["lines"]
                    if ln["quantity"].startswith("floater mass / critical mass"))
        assert line["status"] != PASS, (name, latency, mass, line)
