"""J1-J5 on synthetic signals whose lead, lag, error and peak are known by construction
(docs/reference/criteria.md). Each bound is the construction's own number, never a twin output."""
import math

import numpy as np
import pytest

from rthmt_mj.procedures import criteria
from rthmt_mj.procedures.dry_metrics import lag_ms

DT_S = 0.001  # the PLC cycle
# the parabola through three samples of a smooth peak: well under a tenth of a sample
SUBSAMPLE_TOL_MS = 0.1


def _broadband(n, seed=0):
    """A smooth random force: white noise through a 5-sample moving average, twice (its
    cross-correlation has one sharp peak, unlike a sine's)."""
    rng = np.random.default_rng(seed)
    x = rng.standard_normal(n + 200)
    kernel = np.ones(25) / 25
    return np.convolve(np.convolve(x, kernel, "same"), kernel, "same")


def _delayed(signal_fn, t_s, delay_s):
    return signal_fn(t_s - delay_s)


def _sine(t_s):
    # 0.7 Hz model scale: the regular wave's band; longer than twice the +-200 ms window
    return 3.0 * np.sin(2 * math.pi * 0.7 * t_s) + 1.0 * np.sin(2 * math.pi * 1.9 * t_s + 0.3)


@pytest.mark.parametrize("delay_ms", [12.0, 3.4, 0.0, -7.0, -41.6, 150.0, -150.0])
def test_j1_is_the_known_delay_a_lead_negative(delay_ms):
    t = np.arange(8000) * DT_S
    desired = _sine(t)
    achieved = _delayed(_sine, t, delay_ms * 1e-3)
    j1 = criteria.tracking(desired, achieved, DT_S)["J1_ms"]
    assert j1 == pytest.approx(delay_ms, abs=SUBSAMPLE_TOL_MS)


@pytest.mark.parametrize("delay_samples", [17, -17, -3])
def test_j1_on_a_broadband_force_shifted_by_whole_samples(delay_samples):
    x = _broadband(6000)
    desired = x[100:5100]
    achieved = x[100 - delay_samples:5100 - delay_samples]
    assert lag_ms(desired, achieved, DT_S) == pytest.approx(delay_samples, abs=SUBSAMPLE_TOL_MS)


@pytest.mark.parametrize("delay_ms", [300.0, -300.0])
def test_a_delay_outside_the_window_is_none_not_the_edge(delay_ms):
    # a slow force (0.25 Hz) 300 ms behind or ahead, window +-200 ms: the correlation grows
    # towards the window's edge, which is no peak (the old one-sided search read any lead as
    # its edge, 0.00 ms)
    t = np.arange(12000) * DT_S
    slow = lambda t_s: np.sin(2 * math.pi * 0.25 * t_s)  # noqa: E731
    desired, achieved = slow(t), _delayed(slow, t, delay_ms * 1e-3)
    assert criteria.tracking(desired, achieved, DT_S)["J1_ms"] is None
    assert math.isnan(lag_ms(desired, achieved, DT_S))


def test_j2_j3_are_the_constructed_error_over_the_desired_force():
    t = np.arange(6000) * DT_S
    desired = 10.0 * np.sin(2 * math.pi * 0.7 * t)  # std 10/sqrt 2, peak 10
    err = 0.5 * np.sin(2 * math.pi * 5.0 * t)  # std 0.5/sqrt 2, peak 0.5
    err[3000] = 2.0  # one spike: J3's max
    m = criteria.tracking(desired, desired + err, DT_S)
    assert m["J2_pct"] == pytest.approx(100.0 * np.std(err) / np.std(desired), rel=1e-9)
    assert m["J2_pct"] == pytest.approx(5.0, abs=0.1)
    assert m["J3_pct"] == pytest.approx(100.0 * 2.0 / 10.0, rel=1e-3)


def test_j4_j5_of_a_surge_against_its_reference():
    t = np.arange(4000) * DT_S
    reference = 0.2 * np.cos(2 * math.pi * 0.5 * t)
    surge = 1.1 * reference  # 10 % too large everywhere
    m = criteria.response(surge, reference)
    assert m["J4_pct"] == pytest.approx(10.0, rel=1e-6)
    assert m["J5_pct"] == pytest.approx(10.0, rel=1e-6)
    # a flat reference has no variation to judge against
    assert criteria.response(surge, np.zeros_like(surge))["J4_pct"] is None


def test_lag_parts_add_up_to_j1_with_a_leading_stage():
    # desired -> command 6 ms late, command -> spring 4 ms early (a stage that advances the
    # force), spring -> ring 10 ms late: parts 6, -4, 10, J1 12
    t = np.arange(8000) * DT_S
    desired = _sine(t)
    command = _delayed(_sine, t, 0.006)
    spring = _delayed(_sine, t, 0.002)
    ring = _delayed(_sine, t, 0.012)
    parts = criteria.lag_parts(desired, command, spring, ring, DT_S)
    assert parts["desired_to_command"] == pytest.approx(6.0, abs=SUBSAMPLE_TOL_MS)
    assert parts["command_to_spring"] == pytest.approx(-4.0, abs=2 * SUBSAMPLE_TOL_MS)
    assert parts["spring_to_ring"] == pytest.approx(10.0, abs=2 * SUBSAMPLE_TOL_MS)
    j1 = criteria.tracking(desired, ring, DT_S)["J1_ms"]
    assert sum(parts.values()) == pytest.approx(j1, abs=1e-9)
