"""A trip is classified from its own time series (rthmt_mj/record/trip_analysis.py)."""
import numpy as np
import pytest

from rthmt_mj.record.trip_analysis import classify_trip

DT = 0.001
SCEN = {"drive": {"software_limit_left_m": 0.4, "software_limit_right_m": 0.35},
        "rig": {"surge_limit_m": 0.4}}
CAUSE = "left drive set point beyond its software limit"


def _series(target, force):
    t = np.arange(len(target)) * DT
    return {"t_s": t, "target_left_m": np.asarray(target), "target_right_m": np.zeros(len(t)),
            "force_command_n": np.asarray(force), "surge_m": np.zeros(len(t))}


def test_a_growing_5_hz_oscillation_is_found_with_its_frequency_and_growth():
    t = np.arange(0, 6, DT)
    force = 0.5 * np.exp(1.2 * t) * np.sin(2 * np.pi * 5.0 * t) + 2.0 * np.sin(2 * np.pi * t / 5)
    target = 0.1 + 0.3 * np.exp(1.2 * (t - 6)) * np.sin(2 * np.pi * 5.0 * t)
    out = classify_trip(_series(target, force), t[-1], CAUSE, SCEN)
    assert out["kind"] == "growing oscillation"
    assert out["frequency_hz"] == pytest.approx(5.0, abs=0.4)
    assert out["growth_per_s"] == pytest.approx(1.2, rel=0.15)
    assert "5.0" in out["text"] and "1/s" in out["text"]


def test_a_slow_stroke_past_the_limit_is_quasi_static_with_stroke_and_limit():
    t = np.arange(0, 20, DT)
    target = 0.41 * t / t[-1]  # walks to 0.41 m over 20 s
    force = 3.0 * np.sin(2 * np.pi * t / 20) + 0.01 * np.sin(2 * np.pi * 5 * t)
    out = classify_trip(_series(target, force), t[-1], CAUSE, SCEN)
    assert out["kind"] == "quasi-static stroke"
    assert out["stroke_m"] == pytest.approx(0.41, abs=1e-3) and out["limit_m"] == 0.4
    assert "+0.410 m against its +-0.4 m limit" in out["text"]


def test_a_set_point_jump_without_oscillation_is_named_with_its_size():
    t = np.arange(0, 5, DT)
    target = np.where(t > 4.95, 0.45, 0.1)
    out = classify_trip(_series(target, np.sin(2 * np.pi * t / 5)), t[-1], CAUSE, SCEN)
    assert out["kind"] == "set-point jump" and out["jump_m"] == pytest.approx(0.35)
    assert "350.0 mm" in out["text"]


def test_link_and_fem_faults_are_named():
    t = np.arange(0, 5, DT)
    data = _series(np.zeros(len(t)), np.zeros(len(t)))
    assert classify_trip(data, 4.0, "link watchdog: no new force", SCEN)["kind"] == "link or FEM fault"
    out = classify_trip(data, 4.0, "link fault", SCEN, fem_error="FEM diverged at t=3 s")
    assert "FEM diverged" in out["text"]


def test_a_stroke_with_a_small_ripple_is_not_called_an_oscillation():
    """The command's ripple grows as the stroke bends (a 5 s sine's crest), but it is the
    mean that takes the set point to its limit."""
    t = np.arange(0, 6, DT)
    target = 0.41 * np.sin(2 * np.pi * t / 24) + 0.005 * np.exp(0.5 * t) / np.exp(3) * np.sin(
        2 * np.pi * 2 * t)
    force = -35 * np.sin(2 * np.pi * t / 10) + 0.5 * np.exp(0.6 * t) / np.exp(3.6) * np.sin(
        2 * np.pi * 2 * t)
    out = classify_trip(_series(target, force), t[-1], CAUSE, SCEN)
    assert out["kind"] == "quasi-static stroke", out["text"]


def test_a_surge_trip_is_judged_against_the_surges_own_stroke_limit():
    """A scenario's rig.coupled.surge.stroke_limit_m (rthmt_mj/rig/limits.py) over the
    rig-wide rig.surge_limit_m."""
    t = np.arange(0, 20, DT)
    data = _series(np.zeros(len(t)), 3.0 * np.sin(2 * np.pi * t / 20))
    data["surge_m"] = 0.31 * t / t[-1]
    cause = "carriage surge beyond its limit"
    assert classify_trip(data, t[-1], cause, SCEN)["limit_m"] == 0.4
    own = {**SCEN, "rig": {"surge_limit_m": 0.4, "coupled": {"surge": {"stroke_limit_m": 0.3}}}}
    assert classify_trip(data, t[-1], cause, own)["limit_m"] == 0.3
