"""The in-water numerical reference checked against an estimate that shares no code with it
(issue 32, item 4): studies/inwater_reference_check.py writes
tests/reference/inwater_reference_check.json (`python -m studies.inwater_reference_check
--out tests/reference/inwater_reference_check.json`, minutes: MoorDyn at the ~220 s full-scale
surge period); the suite checks the file's agreement and that the reference still decays as
the file says (a short live run)."""
from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

REF = Path(__file__).parent / "reference" / "inwater_reference_check.json"

# The period of the 1-DOF estimate, sqrt((m + A11) / k): the Ca of DNV-RP-C205's tables are
# good to about 10 %, and 10 % of the 149 kg added mass of a 555 kg hull moves the period by
# 1.3 %; the surge-pitch coupling the estimate leaves out is of the same order. Bound 3 %.
PERIOD_TOLERANCE = 0.03
# The damping ratio: the estimate linearises the hull's quadratic drag at the first half
# cycle's mean amplitude (equal energy per cycle) and takes the lines' damping from MoorDyn's
# first harmonic at that amplitude; the first-overshoot measure of a quadratically damped
# decay and the linearised ratio differ by up to ~10 % between the half cycle's ends
# (the drag is 8 / 3 pi w X of the amplitude X, which falls 17 % over it). Bound 15 %.
DAMPING_TOLERANCE = 0.15


def test_the_reference_decays_with_the_estimated_period_and_damping():
    r = json.loads(REF.read_text())
    ref, est = r["reference"], r["estimate"]
    assert ref["period_s"] == pytest.approx(est["period_s"], rel=PERIOD_TOLERANCE)
    assert ref["damping_ratio"] == pytest.approx(est["damping_ratio"], rel=DAMPING_TOLERANCE)
    # the parts: MoorPy's quasi-static secant and MoorDyn's dynamic stiffness agree (the
    # lines' inertia is small at a ~220 s full-scale period: 2 % [assumption])
    assert est["moorpy_secant_k_model_n_per_m"] == pytest.approx(
        est["moordyn_k_real_model_n_per_m"], rel=0.02)
    assert 0 < est["damping_ratio_lines"] < est["damping_ratio"]


def test_the_simulations_added_mass_is_the_hand_calculation():
    """The hull's surge added mass as rthmt_mj.water.hydro puts it on the joint equals the
    study's by-hand sum over the MJCF's members (columns Ca 1.0 on the wet volume, the two
    broadside pontoons 0.6), and that sum is the arithmetic of the MJCF's numbers."""
    from rthmt_mj.rig.model import RigModel
    from rthmt_mj.scaling import for_scenario
    from studies.inwater_reference_check import hull_by_hand, scenario

    s = scenario()
    hand = hull_by_hand(s)
    # 4 columns r 0.16 m wet from z = -0.217 m (0.0165 - 0.2335) to 0; 2 pontoons 0.3 x 1.1 x 0.2 m
    columns = 4 * 1000.0 * math.pi * 0.16 ** 2 * 0.217
    pontoons = 2 * 0.6 * 1000.0 * 0.3 * 1.1 * 0.2
    assert hand["added_mass_kg"] == pytest.approx(columns + pontoons, rel=1e-9)
    mdl = RigModel(s.rig, water=s.water, scales=for_scenario(s), seed=s.seed)
    assert mdl.hydro.added_mass_surge_kg == pytest.approx(hand["added_mass_kg"], rel=1e-9)


def test_the_reference_still_decays_as_the_checked_file_says():
    """A live regression of the file: the reference's first two crossings of the rest and its
    first overshoot (24 s of model time), against the file's. The file is regenerated only
    with the study (module docstring) after a change of the hull, the water or the FEM."""
    from studies.inwater_reference_check import measured, reference_decay, scenario

    r = json.loads(REF.read_text())["reference"]
    t, x = reference_decay(scenario(), 24.0)
    m = measured(t, x)
    # 0.1 % of a crossing time is 7-22 ms: 7-22 PLC cycles; the float path may differ
    # between numpy/MuJoCo releases, not by that
    assert m["crossings_s"][:2] == pytest.approx(r["crossings_s"][:2], rel=1e-3)
    assert m["damping_ratio"] == pytest.approx(r["damping_ratio"], rel=1e-2)
