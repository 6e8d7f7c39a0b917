"""Decay of the dry rig against thesis 8.1 / 5.2.13 and the analytic Coulomb oscillator."""
import math

import numpy as np
import pytest

from rthmt_mj.experiments.metrics import coulomb_decay
from tests.helpers import run_kind

DECREMENT_TOL = 0.10  # issue: decrement per period 4F/k within 10 %
ANALYTIC_TOL = 0.05  # issue: period and decrement within 5 % of the Coulomb solution


def test_thesis_decay_rests_within_2_to_3_5_periods():
    result, _ = run_kind("decay", duration_s=12.0)
    assert 2.0 <= result["periods_to_rest"] <= 3.5
    assert result["natural_period_s"] == pytest.approx(result["analytic_period_s"], rel=0.02)


def test_decrement_per_period_is_4F_over_k():
    result, _ = run_kind("decay", duration_s=12.0)
    k_total = 2 * 60.9
    expected = 4 * 3.40 / k_total  # table 8.1 kinetic friction, two springs of 60.9 N/m
    ext = np.abs(result["extremes_m"])
    decrements = ext[:-2] - ext[2:]
    assert len(decrements) >= 2
    for d in decrements:
        assert d == pytest.approx(expected, rel=DECREMENT_TOL)


def test_rest_position_scatters_1_to_3_cm_over_10_releases():
    rests = [run_kind("decay", seed=seed, duration_s=8.0)[0]["rest_position_m"]
             for seed in range(10)]
    spread = max(rests) - min(rests)
    assert 0.01 <= spread <= 0.03, spread  # thesis 5.2.13: 1-2 cm over 10 releases


def test_other_parameters_match_the_analytic_coulomb_solution():
    mass, friction, k = 30.0, 2.0, 100.0
    result, bench = run_kind("decay", duration_s=25.0, seed=3,
                             rig={"carriage_mass_kg": mass, "friction_static_n": friction,
                                  "friction_kinetic_n": friction,
                                  "spring_stiffness_n_per_m": k},
                             decay={"release_scatter_m": 0.0})
    k_total = 2 * k
    start = bench.rig.carriage_zero_m  # equilibrium of the springs is x = 0
    amplitude = result["release_offset_m"] + start
    ref = coulomb_decay(amplitude, mass, k_total, friction, friction)
    assert result["natural_period_s"] == pytest.approx(ref["natural_period_s"], rel=ANALYTIC_TOL)
    ext = np.abs(result["extremes_m"])
    measured = np.mean(ext[:-2] - ext[2:])
    assert measured == pytest.approx(ref["decrement_per_period_m"], rel=ANALYTIC_TOL)
    # the same number of swings as the analytic solution, and the same final rest
    assert len(result["extremes_m"]) == len(ref["extremes_from_equilibrium_m"]) - 1
    rest_rig = result["rest_position_m"] + start
    assert rest_rig == pytest.approx(ref["extremes_from_equilibrium_m"][-1], abs=2e-3)
    assert math.isfinite(result["periods_to_rest"])
