"""The regression baselines' tolerance (tests/reference/regression.py) passes what only
round-off moves and fails what a change of the physics moves."""
import json
import math

import pytest

from studies.make_loop_fingerprint import CASES, compare, fingerprint
from studies.make_shipped_baseline import OUT, compare as compare_baseline, record
from tests.reference.regression import max_step, number_close, resolution, summary_close

BASELINE = json.loads(OUT.read_text())


def test_a_summary_number_may_move_by_its_last_digit_only():
    assert resolution(16.24) == pytest.approx(0.01)
    assert resolution(2.528) == pytest.approx(0.001)
    assert resolution(1.5e-07) == pytest.approx(1e-8)
    assert summary_close(16.25, 16.24) and not summary_close(16.26, 16.24)
    assert summary_close(750, 750) and not summary_close(751, 750)  # counts are exact
    assert summary_close("0.050 s drives on", "0.051 s drives on")
    assert not summary_close("0.050 s drives off", "0.050 s drives on")
    assert not summary_close(16.24, 16.24 + 1e-12, exact=True)


def test_a_signal_may_move_by_one_cycles_step_plus_a_millionth_of_its_range():
    ramp = [0.001 * i for i in range(100)]  # 1 mm a cycle
    assert max_step(ramp) == pytest.approx(0.001)
    assert max_step([0.0, math.nan, 0.5, 0.25]) == pytest.approx(0.5)
    assert number_close(0.0995, 0.099, scale=0.099, step=0.001)
    assert not number_close(0.1005, 0.099, scale=0.099, step=0.001)
    assert number_close(1.0 + 5e-7, 1.0, scale=1.0)  # a constant signal: the range's 1e-6
    assert not number_close(1.0 + 5e-6, 1.0, scale=1.0)


def test_the_shipped_baseline_fails_on_a_spring_one_percent_stiffer():
    # the thesis' 60.9 N/m springs [6] as 61.5: the decay's period and amplitude move
    name = "decay"
    wrong = record(name, BASELINE[name]["overrides"] + ["rig.spring_stiffness_n_per_m=61.5"])
    assert compare_baseline(name, wrong, BASELINE[name])


def test_the_loop_fingerprint_fails_on_a_carriage_one_percent_heavier():
    ref = json.loads((OUT.parent / "loop_fingerprint.json").read_text())["rthmt_regular"]
    file, overrides = CASES["rthmt_regular"]
    CASES["wrong"] = (file, overrides + ["rig.carriage_mass_kg=15.15"])
    try:
        got = fingerprint("wrong")
    finally:
        del CASES["wrong"]
    assert compare(got, ref)
