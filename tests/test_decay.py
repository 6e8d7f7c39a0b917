"""Decay of the dry rig against thesis 8.1 / 5.2.13 and the analytic Coulomb oscillator."""
import math

import numpy as np
import pytest

from rthmt_mj.procedures.dry_metrics import coulomb_decay
from tests.helpers import run_kind

DECREMENT_TOL = 0.10  # issue: decrement per period 4F/k within 10 %
ANALYTIC_TOL = 0.05  # issue: period and decrement within 5 % of the Coulomb solution


def test_thesis_decay_rests_after_the_periods_coulomb_friction_predicts():
    """A prediction: the friction comes from the towing tests of table 8.1, the decay [8.1]
    is a second, independent measurement. The twin must stop after exactly the swings of a
    Coulomb oscillator with that friction, released from the same point (a model with wrong
    friction, springs or mass fails), and that must lie in the thesis' 2-3 periods."""
    result, bench = run_kind("decay", duration_s=12.0)
    amplitude = result["release_offset_m"] + bench.rig.carriage_zero_m
    ref = coulomb_decay(amplitude, 15.0, 2 * 60.9, 3.40, 2.81)
    predicted = (len(ref["extremes_from_equilibrium_m"]) - 1) / 2.0  # the last is the rest
    assert result["periods_to_rest"] == predicted
    assert 2.0 <= result["periods_to_rest"] <= 3.0  # [8.1] 'about three', [RIG facts] 2-3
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
    """A consistency check, not a prediction: the 1-2 cm of 5.2.13 come from the assumed
    release scatter (decay.release_scatter_m, 5 mm) and start-position scatter
    (rig.start_position_scatter_m, 2 cm) -- see the next test for what the physics gives."""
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


def test_rest_band_from_the_physics_alone():
    """Without any assumed scatter, where can the carriage come to rest? Anywhere the springs
    cannot overcome static friction: within +-F/k of equilibrium (F the larger of the two
    friction limits), 2 x 3.40 N / 121.8 N/m = 5.6 cm wide. Releases from 0.20-0.26 m (no
    scatter) land spread over that band: the physics allows the 1-2 cm of 5.2.13 and more."""
    k_total, hold = 2 * 60.9, 3.40
    rests = []
    for offset in (0.20, 0.21, 0.22, 0.23, 0.24, 0.25, 0.26):
        result, bench = run_kind("decay", duration_s=8.0, decay={"release_offset_m": offset,
                                                                  "release_scatter_m": 0.0},
                                 rig={"start_position_scatter_m": 0.0})
        rests.append(result["rest_position_m"] + bench.rig.carriage_zero_m)
        ref = coulomb_decay(offset, 15.0, k_total, hold, 2.81)
        assert rests[-1] == pytest.approx(ref["extremes_from_equilibrium_m"][-1], abs=2e-3)
    assert all(abs(r) <= hold / k_total + 1e-3 for r in rests)
    assert max(rests) - min(rests) > 0.02
