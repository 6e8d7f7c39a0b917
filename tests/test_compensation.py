"""Issue 17: the PLC's delay compensators, friction estimator and stability guard (ST
function blocks in rthmt_mj/rigs/dry/plc, docs/explanation/compensation.md), each tested against what it must
do and against the same loop without it."""
import dataclasses
import math

import numpy as np
import pytest

from rthmt_mj.loop.hybrid import HybridRun
from rthmt_mj.rig.friction import StribeckLaw, friction_law
from rthmt_mj.rig.params import RigConfig
from rthmt_mj.scenario import load_scenario
from tests.plc_helpers import ST_DIR, plc_from

SCENARIOS = ST_DIR.parents[3] / "rthmt_mj" / "scenarios"
DT = 0.001


def _fb(tmp_path, name, decls, body):
    return plc_from(tmp_path, body, decls, extra=(ST_DIR / f"{name}.st").read_text())


# ------------------------------------------------------------------ (a) surge predictor
def _predict(tmp_path, x, order, horizon_s, enable=True, spacing=8):
    p = plc_from(tmp_path, "fb(fIn_m := x, bEnable := en, nOrder := n, nSpacing := sp, "
                           "bMeasured := FALSE, fHorizonFixed_s := h);",
                 "fb : FB_SurgePredictor; x : LREAL; en : BOOL; n : INT; sp : INT; h : LREAL;",
                 extra=(ST_DIR / "FB_SurgePredictor.st").read_text())
    p.write("T.en", enable)
    p.write("T.n", order)
    p.write("T.sp", spacing)
    p.write("T.h", horizon_s)
    out = []
    for v in x:
        p.write("T.x", float(v))
        p.scan()
        out.append(p.read("T.fb.fOut_m"))
    return np.array(out)


@pytest.mark.parametrize("order", [1, 2, 3])
def test_the_predictor_is_exact_on_a_polynomial_of_its_order(tmp_path, order):
    t = np.arange(200) * DT
    x = 0.01 + 0.3 * t - 0.8 * t ** 2 + 2.0 * t ** 3
    poly = np.polyfit(t, x, 3)
    h = 0.009
    exact = np.polyval(np.polyfit(t, x, order), t + h) if order == 3 else None
    out = _predict(tmp_path, np.polyval(np.polyfit(t, x, order), t), order, h)
    truth = np.polyval(np.polyfit(t, x, order), t + h)
    assert np.abs(out[100:] - truth[100:]).max() < 1e-12
    assert exact is None or np.abs(exact - np.polyval(poly, t + h)).max() < 1e-12


@pytest.mark.parametrize("order", [1, 2, 3])
def test_the_predictor_cuts_the_lag_of_a_3_hz_sine(tmp_path, order):
    # the runaway's 3 Hz: predicting 9 ms ahead from samples 8 cycles apart
    t = np.arange(1500) * DT
    w = 2 * math.pi * 3.0
    h = 0.009
    x = 0.01 * np.sin(w * t)
    out = _predict(tmp_path, x, order, h)
    future = 0.01 * np.sin(w * (t + h))
    err_plain = np.abs(x - future)[500:].max()
    err = np.abs(out - future)[500:].max()
    assert err < 0.25 * err_plain, (err, err_plain)


def test_the_predictor_disabled_passes_the_surge_through(tmp_path):
    x = np.random.default_rng(0).normal(size=100)
    assert np.array_equal(_predict(tmp_path, x, 3, 0.01, enable=False), x)


def test_the_horizon_is_the_loop_delay_the_plc_measures(tmp_path):
    # a force stamped every 4 cycles arrives 3 cycles after its stamp and is held 4: its age
    # at the PLC is 3, 4, 5, 6 ms, 4.5 ms on average, plus the stamp's lead
    p = plc_from(tmp_path, "t := t + 0.001; fb(fIn_m := 0.0, bEnable := TRUE, fPlcTime_s := t,"
                           " fStamp_s := stamp, fStampLead_s := 0.004, fAgeFilter_s := 0.2);",
                 "fb : FB_SurgePredictor; t : LREAL; stamp : LREAL;",
                 extra=(ST_DIR / "FB_SurgePredictor.st").read_text())
    for k in range(1, 2500):
        due = (k - 3) // 4 * 4  # the newest stamp that has arrived by cycle k
        p.write("T.stamp", max(due, 1) * DT)
        p.scan()
    assert p.read("T.fb.fAge_s") == pytest.approx(0.0045 + 0.004, abs=3e-4)
    assert p.read("T.fb.fHorizon_s") == pytest.approx(p.read("T.fb.fAge_s"))


# ------------------------------------------------------------------ (c) adaptive compensator
def test_the_adaptive_compensator_identifies_a_drive_lag_online(tmp_path):
    # a drive following its set point as 1 / (1 + tau s), tau = 20 ms, gain 0.97; the
    # compensator is told 10 ms and finds both
    p = plc_from(tmp_path, "fb(fCommand_m := u, fMeasured_m := y, fDesired_m := u, "
                           "bEnable := TRUE, fDelay0_s := 0.01, fForget := 0.999);",
                 "fb : FB_AdaptiveComp; u : LREAL; y : LREAL;",
                 extra=(ST_DIR / "FB_AdaptiveComp.st").read_text())
    tau, gain = 0.020, 0.97
    y = 0.0
    for k in range(6000):
        t = k * DT
        u = 0.05 * math.sin(2 * math.pi * 0.7 * t) + 0.01 * math.sin(2 * math.pi * 3.1 * t)
        p.write("T.u", u)
        p.write("T.y", y)
        p.scan()
        y += DT / tau * (gain * u - y)
    assert p.read("T.fb.fDelay_s") == pytest.approx(tau, rel=0.1)
    assert p.read("T.fb.fGain") == pytest.approx(gain, rel=0.02)


# ------------------------------------------------------------------ the guard, by itself
def _guard(tmp_path, lag_s, trip_j=0.03):
    # a growing 3 Hz oscillation of the floater; the numerical mooring is a damper
    # F = -c v, the actuation delivers it lag_s late
    p = plc_from(tmp_path, "fb(bEnable := TRUE, bArm := TRUE, fAchieved_N := fa, fSurge_m := x,"
                           " fFemForce_N := fn, fAge_s := 0.0, fExtra_N := 0.0,"
                           " fTrip_J := trip);",
                 "fb : FB_StabilityGuard; fa : LREAL; x : LREAL; fn : LREAL; trip : LREAL;",
                 extra=(ST_DIR / "FB_StabilityGuard.st").read_text())
    p.write("T.trip", trip_j)
    c, w = 20.0, 2 * math.pi * 3.0
    amp = lambda t: 0.002 * math.exp(1.0 * t)  # noqa: E731
    vel = lambda t: amp(t) * (w * math.cos(w * t) + math.sin(w * t))  # noqa: E731
    for k in range(4000):
        t = k * DT
        p.write("T.x", amp(t) * math.sin(w * t))
        p.write("T.fn", -c * vel(t))
        p.write("T.fa", -c * vel(t - lag_s))
        p.scan()
        if p.read("T.fb.bTripped"):
            return t
    return None


def test_the_guard_trips_a_lagging_actuation_and_not_a_faithful_one(tmp_path):
    assert _guard(tmp_path, 0.0) is None
    t_trip = _guard(tmp_path, 0.040)
    assert t_trip is not None and t_trip < 3.5


# ------------------------------------------------------------------ in the loop
def _run(name, overrides, seed=None):
    s = load_scenario(SCENARIOS / name, overrides, seed=seed)
    s = dataclasses.replace(s, reference=dataclasses.replace(s.reference, enabled=False))
    h = HybridRun(s)
    return h, h.run()


def test_the_guard_trips_the_runaway_before_the_limit_would():
    # instability.toml (2 kg): without the guard the mooring drive's set point passes its
    # software limit (measured 4.18 s); the guard trips with its own cause well before
    plain = _run("instability.toml", ["duration_s=6"])[1]
    guarded = _run("instability.toml", ["duration_s=6", "rthmt.stability_guard=true"])[1]
    assert "software limit" in plain.trip_cause
    assert guarded.trip_cause.startswith("stability guard")
    assert guarded.trip_time_s < plain.trip_time_s - 0.5
    assert guarded.drives_off_time_s == pytest.approx(guarded.trip_time_s, abs=2e-3)


@pytest.mark.parametrize("twin_n, given_n", [(3.40 * 1.3, 3.40), (3.40, 3.40 * 0.7)])
def test_the_friction_estimator_finds_the_twins_friction_from_30_percent_off(twin_n, given_n):
    h, r = _run("rthmt_regular.toml", ["duration_s=12", f"rig.friction_kinetic_n={twin_n}",
                                       "rthmt.friction_compensation=true",
                                       "rthmt.friction_estimator=true",
                                       f"rthmt.friction_compensation_n={given_n}"])
    assert r.outcome == "completed"
    est = h.plc.read("SurgeForce.fbFricEst.fEstimate_N")
    assert est == pytest.approx(twin_n, rel=0.08), est
    # without the estimator the feed-forward keeps what it was given
    assert h.plc.read("SurgeForce.FrictionUsed") == pytest.approx(est)


def test_drive_compensators_shorten_j1_on_the_benchmarks_signals():
    # J1 (the benchmark's lag of the rings' force behind the desired force, nothing shifted)
    # with the RTHMT tuning, 14 s: measured 2026-12-17 none 33 ms; (b) and (c) lower
    from tests.rthmt_helpers import hybrid_file

    base = hybrid_file(SCENARIOS / "rthmt_regular.toml", ["duration_s=14"])[2]
    ff = hybrid_file(SCENARIOS / "rthmt_regular.toml",
                     ["duration_s=14", "rthmt.drive_feedforward=true"])[2]
    ad = hybrid_file(SCENARIOS / "rthmt_regular.toml",
                     ["duration_s=14", "rthmt.adaptive_compensation=true"])[2]
    print("J1", base["J1_ms"], ff["J1_ms"], ad["J1_ms"])
    assert ff["J1_ms"] < base["J1_ms"] - 3.0
    assert ad["J1_ms"] < base["J1_ms"] - 3.0
    # the drive's part of J1 is what they shorten
    assert ff["lag_parts_ms"]["command_to_spring"] < base["lag_parts_ms"]["command_to_spring"]


# ------------------------------------------------------------------ Stribeck friction
def test_stribeck_law_meets_the_measured_kinetic_friction_and_rises_with_speed():
    law = friction_law(dataclasses.replace(RigConfig(), friction_law="stribeck"))
    assert isinstance(law, StribeckLaw)
    assert law.force_n(0.15) == pytest.approx(3.40, rel=1e-9)
    assert law.force_n(1e-6) == pytest.approx(2.81, rel=1e-3)  # the breakaway
    assert law.force_n(0.5) > law.force_n(0.15)
    assert friction_law(RigConfig()) is None  # default: Coulomb, as before


def test_stribeck_friction_in_a_tow_test_depends_on_the_speed():
    from tests.helpers import run_kind

    def tow(speed, law):
        rig = {"springs_attached": False, "friction_law": law}
        return run_kind("friction_kinetic", rig=rig,
                        friction={"tow_speed_m_per_s": speed})[0]["kinetic_friction_n"]

    # the tow test's own bias at a speed (its settle distance) is the same for both laws:
    # the Stribeck law's excess over Coulomb's 3.40 N, at 0.30 against 0.05 m/s, is the law's
    law = friction_law(dataclasses.replace(RigConfig(), friction_law="stribeck"))
    rise = ((tow(0.30, "stribeck") - tow(0.30, "coulomb"))
            - (tow(0.05, "stribeck") - tow(0.05, "coulomb")))
    assert rise == pytest.approx(law.force_n(0.30) - law.force_n(0.05), rel=0.25)


def test_trip_analysis_names_the_guards_trip():
    from rthmt_mj.loop.plc_setup import TRIP_CAUSES
    from rthmt_mj.record.trip_analysis import classify_trip

    t = np.arange(0, 4, DT)
    force = 0.5 * np.exp(1.2 * t) * np.sin(2 * np.pi * 3.0 * t)
    data = {"t_s": t, "force_command_n": force, "target_left_m": 0.05 * np.sin(t),
            "target_right_m": np.zeros(len(t)), "surge_m": np.zeros(len(t))}
    out = classify_trip(data, t[-1], TRIP_CAUSES[10],
                        {"drive": {"software_limit_left_m": 0.4}})
    assert out["kind"] == "stability guard"
    assert "3.0" in out["text"] and "0.4 m limit" in out["text"]
