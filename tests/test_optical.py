"""The optical tracker (rthmt_mj/rig/optical.py), the PLC's pose filter (FB_PoseFilter in
ReadTracking) and the tracker in the RTHMT loop for the hull in water."""
from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from rthmt_mj.loop.plc_setup import TRIP_CAUSES, rig_plc, start_up
from rthmt_mj.loop.tracking import filter_delay_s, sensor_delay_s
from rthmt_mj.rig.package import package_of
from rthmt_mj.shipped import SCENARIOS_DIR
from rthmt_mj.rig.optical import OpticalTracker, TrackingConfig, euler_from_matrix, \
    matrix_from_euler, uses_tracking
from rthmt_mj.scenario import load_scenario

SCENARIOS = Path(__file__).resolve().parents[1] / "rthmt_mj" / "scenarios"
CYCLE_S = 0.001
EYE = np.eye(3)


def _frames(cfg, duration_s, motion=lambda t: 0.0, seed=1):
    tr = OpticalTracker(cfg, CYCLE_S, np.random.default_rng(seed))
    tr.keep_frames = True
    arrived = []
    for k in range(int(round(duration_s / CYCLE_S))):
        t = k * CYCLE_S
        if tr.due(t):
            tr.capture(t, (motion(t), 0.0, 0.0), EYE)
        f = tr.cycle(t)
        if f is not None and (not arrived or arrived[-1][1] is not f):
            arrived.append((t, f))
    return tr, arrived


def test_frames_come_at_the_frame_rate_with_the_configured_latency():
    cfg = TrackingConfig(frame_rate_hz=100.0, noise_mm=0.0, dropout_rate_per_s=0.0,
                         outlier_rate_per_s=0.0)
    tr, arrived = _frames(cfg, 2.0, motion=lambda t: 0.1 * t)
    assert len(tr.frames) == 200  # 100 Hz over 2 s
    assert [f.number for f in tr.frames] == list(range(1, 201))
    stamps = np.array([f.timestamp_us for f in tr.frames])
    assert np.all(np.diff(stamps) == 10_000)  # 10 ms apart, in us
    lo = cfg.exposure_s / 2 + cfg.processing_s + cfg.network_s
    for t, f in arrived:
        lat = t - f.timestamp_us * 1e-6
        assert lo - 1e-9 <= lat <= lo + cfg.jitter_s + CYCLE_S + 1e-9
        # no noise: the frame is the pose at its capture, in mm from the rest
        assert f.position_mm[0] == pytest.approx(0.1 * f.timestamp_us * 1e-6 * 1e3, abs=1e-9)


def test_noise_dropouts_and_outliers_at_their_rates():
    cfg = TrackingConfig(frame_rate_hz=400.0, noise_mm=0.2, dropout_rate_per_s=5.0,
                         dropout_mean_s=0.02, outlier_rate_per_s=4.0, outlier_mm=30.0)
    tr, _ = _frames(cfg, 20.0)
    fr = tr.frames
    good = np.array([f.position_mm[0] for f in fr if f.tracked and not f.outlier])
    assert np.std(good) == pytest.approx(0.2, rel=0.05)  # 7000 samples: 1 % noise on std
    lost = np.mean([not f.tracked for f in fr])
    # a dropout every 0.2 s lasting 0.02 s on average: about 10 % of the time (the next one
    # cannot start inside the last: 5 x 0.02 / (1 + 5 x 0.02) = 9 %); 100 of them
    assert 0.06 < lost < 0.13
    outliers = sum(f.outlier for f in fr)
    assert 4.0 * 20 * 0.6 < outliers < 4.0 * 20 * 1.3
    res_bad = [f.residual_mm for f in fr if f.outlier]
    assert np.median(res_bad) > 5 * cfg.residual_mm  # large residuals flag most outliers
    assert all(math.isnan(f.residual_mm) for f in fr if not f.tracked)


def test_euler_angles_round_trip():
    for e in [(1.0, -2.0, 3.0), (10.0, 20.0, -30.0)]:
        assert euler_from_matrix(matrix_from_euler(e)) == pytest.approx(e, abs=1e-9)


# ------------------------------------------------------------------ the PLC's filter
def _plc(cfg: TrackingConfig, use=True, run=True):
    p = rig_plc(CYCLE_S)
    # the dry package's start-up step for the tracker (rigs/dry/rig.toml)
    s = load_scenario(SCENARIOS_DIR / "rthmt_in_water.toml")
    s = dataclasses.replace(s, tracking=cfg, cycle_s=CYCLE_S)
    step = next(x for x in start_up(package_of(s.rig), s).steps if x.name == "optical tracking")
    for name, value in step.writes.items():
        p.write(name, value)
    p.write("GVL.bUseQTM", use)
    p.write("GVL.runRHTMT", run)
    p.write("MAIN.WatchdogCycles", 0)  # no FEM here: the link watchdog (cause 7) off
    return p


def _feed(p, n, x_mm, residual=0.3):
    p.write_inputs({"qtm_frame": n, "qtm_x_mm": x_mm, "qtm_residual_mm": residual})
    p.scan()
    return p.read("GVL.SurgePosQTM")


def test_low_pass_time_constant_is_the_cutoffs():
    cfg = TrackingConfig(filter_cutoff_hz=5.0)
    p = _plc(cfg)
    _feed(p, 1, 0.0)
    out = [_feed(p, 2, 10.0) for _ in range(200)]  # a 10 mm step, held
    tau_s = 1 / (2 * math.pi * 5.0)
    # first order: 63.2 % after tau (discrete: 1 - (1 - alpha)^k)
    k63 = int(np.argmax(np.array(out) >= 0.01 * (1 - math.exp(-1)))) + 1
    assert k63 * CYCLE_S == pytest.approx(tau_s, abs=CYCLE_S)
    assert filter_delay_s(cfg) == pytest.approx(tau_s)


def test_outlier_and_residual_rejected_with_the_filter_passed_without():
    for filt in (True, False):
        cfg = TrackingConfig(filter=filt, filter_cutoff_hz=1000.0)
        p = _plc(cfg)
        n = 0
        for _ in range(5):  # good frames at 0 mm, 25 Hz
            n += 1
            for _ in range(40):
                _feed(p, n, 0.0)
        n += 1
        jump = _feed(p, n, 100.0)  # 100 mm jump with a good residual
        n += 1
        bad_res = [_feed(p, n, 0.5, residual=8.0) for _ in range(40)][-1]  # residual 8 mm
        rejected = p.read("ReadTracking.fbSurge.nRejected")
        if filt:
            assert abs(jump) < 1e-3 and abs(bad_res) < 1e-3 and rejected == 2
        else:
            assert jump == pytest.approx(0.1) and bad_res == pytest.approx(0.0005)
            assert rejected == 0


def test_dropout_holds_and_flags_then_trips_with_cause_9():
    cfg = TrackingConfig(frame_rate_hz=25.0, trip_after_s=0.5)
    p = _plc(cfg)
    n = 0
    for k in range(200):  # tracked frames at 20 mm, one every 40 cycles
        n += k % 40 == 0
        _feed(p, n, 20.0)
    held = p.read("GVL.SurgePosQTM")
    tripped_at = None
    for k in range(1, 800):
        n += k % 40 == 0
        x = _feed(p, n, math.nan, residual=math.nan)  # the body is not tracked
        assert x == held
        # the last good frame came 40 cycles before this loop: the hold flag after 1.5 frames
        # at 25 Hz (60 cycles)
        assert bool(p.read("GVL.bQTMHold")) == (k + 39 > 60)
        if tripped_at is None and p.read("GVL.bTrip"):
            tripped_at = k
    assert tripped_at + 39 == 501  # more than 500 cycles (0.5 s) without an accepted frame
    assert TRIP_CAUSES[int(p.read("GVL.TripCause"))] == "optical tracking lost"


def test_no_trip_from_tracking_on_the_encoder():
    p = _plc(TrackingConfig(), use=False)
    for _ in range(700):
        _feed(p, 0, math.nan, math.nan)
    assert not p.read("GVL.bTrip")


# ------------------------------------------------------------------ in the loop
def test_in_water_scenarios_track_and_the_dry_rig_keeps_the_encoder():
    water = load_scenario(SCENARIOS / "rthmt_in_water.toml")
    decay = load_scenario(SCENARIOS / "rthmt_decay_in_water.toml")
    dry = load_scenario(SCENARIOS / "rthmt_regular.toml")
    assert uses_tracking(water.tracking, package_of(water.rig).in_water)
    assert uses_tracking(decay.tracking, package_of(decay.rig).in_water)
    assert not uses_tracking(dry.tracking, package_of(dry.rig).in_water)
    assert sensor_delay_s(dry) == 0.0
    # the hull's own chain (rigs/hull [defaults]: tracking.chain = "fusion") is not late
    assert water.tracking.chain == "fusion" and sensor_delay_s(water) == 0.0
    # the thesis' filter at 25 Hz: 5.5 ms latency (half the exposure, processing, network) +
    # 0.5 ms jitter + half a PLC cycle + 20 ms hold (half a frame), and the 5 Hz filter
    filtered = load_scenario(SCENARIOS / "rthmt_in_water.toml", ['tracking.chain="filter"'])
    assert sensor_delay_s(filtered) == pytest.approx(0.0265 + 1 / (2 * math.pi * 5.0))


def test_hull_in_water_loop_runs_on_tracking():
    from rthmt_mj.loop.hybrid import CHANNELS, HybridRun

    s = load_scenario(SCENARIOS / "rthmt_decay_in_water.toml",
                      ["duration_s=2.5", 'tracking.chain="filter"'])  # the thesis' filter
    s = dataclasses.replace(s, tracking=dataclasses.replace(s.tracking, frame_rate_hz=100.0))
    run = HybridRun(s)
    result = run.run()
    assert result.outcome == "completed"
    assert run.plc.read("GVL.bUseQTM")  # the package's start-up switched the PLC to it
    cols = dict(zip(CHANNELS, map(np.array, zip(*result.rows))))
    t, plc_m, true_m = cols["t_s"], cols["surge_m"], cols["surge_true_m"]
    moving = t > 1.0  # the hand pulls the hull out from 0.6 s
    assert np.ptp(true_m[moving]) > 0.01
    # the PLC's surge is the tracked one: behind the true surge by the sensor's delay
    # (frame latency and hold, filter), within the noise
    delay = sensor_delay_s(s)
    lagged = np.interp(t[moving] - delay, t, true_m)
    assert np.max(np.abs(plc_m[moving] - lagged)) < 1.5e-3
    assert np.max(np.abs(plc_m[moving] - lagged)) < 0.5 * np.max(np.abs(plc_m[moving] - true_m[moving]))
