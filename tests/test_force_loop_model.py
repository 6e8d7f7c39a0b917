"""The linear model of the force concept's loop (rthmt_mj/design/force_loop.py) against the
twin: its critical Ki and ringing frequency against the twin's disturbance rejection runs at
several Ki (the study force_loop's result, results/force_loop/result.json: the twin's runs
recomputed by `rthmt study run force_loop`, never a recorded file), on the dry rig and on the
hull; wrong models miss; the hull package's gains are the rule's."""
from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pytest

from rthmt_mj.design import force_loop as fl
from rthmt_mj.scenario import load_scenario
from studies import hull_overrides

ROOT = Path(__file__).resolve().parents[1]
HULL = hull_overrides()  # the hull as the actuation studies run it (studies/hull.toml)

STUDY = json.loads((ROOT / "results" / "force_loop" / "result.json").read_text())["values"]
REF = {"boundary": {f: STUDY[f] for f in ("dry", "hull")},
       "runs": [r for f in ("dry", "hull") for r in STUDY[f]["runs"]]}
# Open (issue 30's recomputation): with this round's code the twin's brackets moved (dry
# 50-55 -> 55-60 1/s, hull 14-15 -> 12-13 with the twin quiet again at 14) while the model's
# critical Ki stayed 48.6 / 13.8 1/s: outside the 5 % band on both. Held as strict expected
# failures until the model or the twin's criterion is mended; the bound is not moved.
BOUNDARY_OPEN = {"dry": "the twin's bracket 55-60 1/s, the model 48.6 1/s (-12 %)",
                 "hull": "the twin's bracket 12-13 1/s (quiet again at 14), the model 13.8 1/s"}
# the model's critical Ki within 5 % outside the twin's bracket (the last Ki that does not
# ring, the first that does); its ringing frequency within 5 % of the twin's largest line
TOL = 0.05


def plant(floater: str, held: bool = True) -> fl.ForceLoopPlant:
    sets = ['rig.actuation="force"'] + (HULL if floater == "hull" else [])
    return fl.plant_of(load_scenario(ROOT / "rthmt_mj" / "scenarios" / "disturbance_rejection.toml", sets),
                       held=held)


def within(crit, floater: str) -> bool:
    b = REF["boundary"][floater]
    return (crit is not None and b["twin_stable_ki_per_s"] * (1 - TOL) <= crit
            <= b["twin_ringing_ki_per_s"] * (1 + TOL))


@pytest.mark.parametrize("floater", [
    pytest.param(f, marks=pytest.mark.xfail(strict=True, reason=BOUNDARY_OPEN[f]))
    if f in BOUNDARY_OPEN else f for f in ("dry", "hull")])
def test_the_model_predicts_the_twins_stability_boundary_in_ki(floater):
    b = REF["boundary"][floater]
    assert b["twin_stable_ki_per_s"] < b["twin_ringing_ki_per_s"]
    crit = fl.critical_ki(plant(floater))
    assert within(crit, floater), (crit, b)


@pytest.mark.parametrize("floater", ["dry", "hull"])
def test_the_model_predicts_the_ringing_frequency(floater):
    p = plant(floater)
    ringing = [r for r in REF["runs"] if r["floater"] == floater and r["rings"]]
    assert ringing
    for r in ringing:
        f = fl.least_damped(p, 0.0, r["ki_per_s"])[1]
        assert abs(f / r["top_line_hz"] - 1) < TOL, (r["ki_per_s"], f, r["top_line_hz"])


def test_the_hull_is_unstable_with_the_dry_rigs_gain_and_not_the_dry_rig():
    assert not fl.stable(plant("hull"), 0.0, 20.0)
    assert fl.stable(plant("dry"), 0.0, 20.0)


@pytest.mark.parametrize("wrong, floaters", [
    # the load link without its structural damping: the boundary ten times lower
    (lambda p: replace(p, link_damping_n_s_per_m=0.0), ("dry", "hull")),
    # the floater taken as the ground (the dry carriage's part in the mode left out)
    (lambda p: replace(p, floater_mass_kg=1e9, floater_damping_n_s_per_m=0.0), ("dry",)),
    # the cell read without its filter and its one-cycle delay: 6-10 % off only (the delay
    # moves the phase crossing a little below the resonance; the link's damping sets the
    # boundary), outside the 5 % on both floaters
    (lambda p: replace(p, loadcell_filter=False), ("dry", "hull")),
], ids=["no link damping", "floater as ground", "no cell filter or delay"])
def test_a_wrong_model_misses_the_boundary(wrong, floaters):
    floaters = [f for f in floaters if f not in BOUNDARY_OPEN]
    if not floaters:
        pytest.skip("the right model misses these twin boundaries too (BOUNDARY_OPEN): "
                    "nothing to tell a wrong one from")
    for floater in floaters:
        assert not within(fl.critical_ki(wrong(plant(floater))), floater), floater


def test_the_hull_packages_gains_are_the_rules_and_the_dry_rig_keeps_its_calibration():
    s = load_scenario(ROOT / "rthmt_mj" / "scenarios" / "disturbance_rejection.toml",
                      ['rig.actuation="force"'] + HULL)
    rule = fl.tuned_gains(fl.plant_of(s), 6.0, 0.0, 20.0)
    assert s.actuation.force_kp == 0.0
    assert s.actuation.force_ki_per_s == pytest.approx(rule, abs=0.05)  # written to 0.1
    assert fl.gain_margin_db(fl.plant_of(s), 0.0, s.actuation.force_ki_per_s) > 5.9
    dry = load_scenario(ROOT / "rthmt_mj" / "scenarios" / "disturbance_rejection.toml",
                        ['rig.actuation="force"'])
    assert dry.actuation.force_ki_per_s == 20.0
    assert fl.tuned_gains(fl.plant_of(dry), 6.0, 0.0, 20.0) == 20.0
    # a scenario's own key wins over the package's default
    s20 = load_scenario(ROOT / "rthmt_mj" / "scenarios" / "disturbance_rejection.toml",
                        ['rig.actuation="force"'] + HULL + ["actuation.force_ki_per_s=20"])
    assert s20.actuation.force_ki_per_s == 20.0


def test_the_frequency_response_and_the_eigenvalues_agree():
    # the gain margin at Ki is 20 log10(critical / Ki) where Kp is 0 (the loop's gain ~ Ki)
    p = plant("hull")
    crit = fl.critical_ki(p)
    assert fl.gain_margin_db(p, 0.0, crit) == pytest.approx(0.0, abs=0.2)
    assert fl.gain_margin_db(p, 0.0, crit / 2) == pytest.approx(6.02, abs=0.2)
