"""The RTHMT loop: link model, start-up, stability, faults, criteria, remedies."""
import math

import numpy as np
import pytest

from rthmt_mj.procedures.criteria import hold_lengths
from rthmt_mj.link.model import Link, LinkConfig
from rthmt_mj.scaling import RIG, Scales
from rthmt_mj.loop.hybrid import CHANNELS
from tests.rthmt_helpers import hybrid

RAMP = {"rampstep_cycles": 1000}


def test_scaling_owns_the_factors():
    s = Scales()
    assert s.length_to_full(0.1) == pytest.approx(3.0)
    assert s.force_to_model(34.0 ** 3) == pytest.approx(1.0)
    assert s.time_to_full(0.008) == pytest.approx(0.008 * math.sqrt(30))
    # a stiffness felt on the rig: force scale over length scale
    assert s.stiffness_to_model(34.0 ** 3 / 30.0) == pytest.approx(1.0)
    assert RIG.mass_to_model(34.0 ** 3) == pytest.approx(1.0)


def test_link_holds_the_force_3_to_6_cycles_4_on_average():
    # thesis 8.2.3: stepwise force in the PLC, 3-6 ms per value, 4 on average
    link = Link(LinkConfig(), 0.001, np.random.default_rng(0))
    held = []
    for k in range(20000):
        if k % 8 == 0:
            for j in range(2):
                link.publish(float(k * 10 + j), (k + 4 * (j + 1)) * 0.001)
        value, _ = link.deliver(k)
        held.append(value)
    holds = hold_lengths(np.array(held[100:]))
    assert 3 <= holds.min() and holds.max() <= 6
    assert holds.mean() == pytest.approx(4.0, abs=0.1)


def test_regular_run_completes_with_a_tracked_force():
    result, data, m = hybrid({"duration_s": 12.0, "rthmt": RAMP})
    assert result.outcome == "completed" and result.trip_time_s is None
    assert [name for _, name in result.sequence] == [
        "options", "drives on, enable, reset/halt", "calibrate spring offsets", "startRTHMT",
        "runRTHMT", "TurnOnWaves"]
    # the benchmark's criteria (Silva et al. 2020): desired = a fresh FEM along the recorded
    # motion, achieved = the force rings. J1's band by hand (studies/regular_run.py): at
    # least the link's part, at most link + the drive's 1/Kv + the rings' Bessel delay and
    # half a 100 Hz sample (docs/VALIDATION.md L-03). It was 18-30 ms, then 14-24 ms, each
    # centred on the J1 of its day: neither came from a reference.
    from rthmt_mj.config import build
    from rthmt_mj.scenario import Scenario
    from studies.regular_run import j1_bounds_ms

    lo, hi = j1_bounds_ms(build(Scenario, {"kind": "rthmt", "duration_s": 12.0, "rthmt": RAMP}))
    assert lo < m["J1_ms"] < hi
    assert m["J2_pct"] < 8.0 and m["J3_pct"] < 15.0
    # the link part, by hand from the link's configuration (not from its code): the surge
    # MAIN sends is a cycle old (1 ms), the 2 ms latency, rounded up to the next cycle
    # (+0.5 ms for the +-1 ms jitter), a value held 0-3 cycles until the next (1.5 ms), and a
    # row's time is the end of its cycle, the scan that used the force its start (1 ms)
    assert m["lag_parts_ms"]["desired_to_command"] == pytest.approx(
        1.0 + 2.0 + 0.5 + 1.5 + 1.0, abs=1.0)
    assert m["link_hold_ms"]["mean"] == pytest.approx(4.0, abs=0.2)
    # the carriage moves, inside its +-0.4 m
    surge = data["surge_m"][data["t_s"] > 5]
    assert 0.05 < np.abs(surge).max() < 0.4
    assert m["J4_pct"] is not None and m["J5_pct"] is not None


def test_light_carriage_runs_away_and_trips_15_kg_does_not():
    # thesis 8.1.2: with a light carriage the loop runs away and the software limit trips
    # "within seconds" of the waves (here: under 10 s after they start, docs/VALIDATION.md
    # L-07); the thesis ran its RTHMT tests with the "rthmt" drive tuning [8.1.1], so the
    # bound is held there. (With the default tuning the 2 kg carriage trips too, later: the
    # bound had been moved to "< 15 s" in a 15 s run on that tuning's output.)
    rthmt_tuning = {"drive": {"tuning": "rthmt"}}
    light, ldata, lm = hybrid({"duration_s": 15.0, "rig": {"carriage_mass_kg": 2.0},
                               "rthmt": RAMP, **rthmt_tuning})
    assert light.outcome == "tripped"
    waves_s = 2.0  # the rthmt section's default TurnOnWaves
    assert light.trip_time_s - waves_s < 10.0
    assert "software limit" in light.trip_cause
    # both drives are off, and before any end stop was reached
    assert light.drives_off_time_s is not None
    assert light.drives_off_time_s - light.trip_time_s < 0.005
    assert light.end_stop_time_s is None or light.end_stop_time_s > light.drives_off_time_s
    # the runaway is an oscillation that grows, not a drift: the command flips sign fast
    t = ldata["t_s"]
    window = (t > light.trip_time_s - 1.0) & (t < light.trip_time_s)
    cmd = ldata["force_command_n"][window] - ldata["force_command_n"][window].mean()
    crossings = np.count_nonzero(np.diff(np.sign(cmd)) != 0)
    assert crossings > 6
    heavy, _, _ = hybrid({"duration_s": 15.0, "rig": {"carriage_mass_kg": 15.0}, "rthmt": RAMP,
                          **rthmt_tuning})
    assert heavy.outcome == "completed"


def test_lost_link_trips_on_the_watchdog_with_drives_off():
    result, data, m = hybrid({"duration_s": 6.0, "rthmt": RAMP,
                              "link": {"fault": "lost", "fault_time_s": 3.0}})
    assert result.outcome == "tripped" and "watchdog" in result.trip_cause
    assert 3.0 < result.trip_time_s < 3.1
    assert result.drives_off_time_s is not None
    # the recording runs past the trip
    assert data["t_s"][-1] >= result.trip_time_s + 0.9


def test_nan_from_the_fem_link_is_a_fault_not_a_crash():
    result, data, _ = hybrid({"duration_s": 5.0, "rthmt": RAMP,
                              "link": {"fault": "nan", "fault_time_s": 3.0}})
    assert result.outcome in ("tripped", "failed")
    assert result.drives_off_time_s is not None
    assert np.isfinite(data["surge_m"]).all()


def test_delay_compensation_judged_on_unshifted_signals():
    # the compensator predicts the surge the FEM gets; the benchmark's desired force is the
    # FEM's force for the carriage's actual motion, nothing shifted: it shortens the lag of
    # the command behind the desired force, and J1 with it
    base = hybrid({"duration_s": 20.0, "rthmt": RAMP})[2]
    comp = hybrid({"duration_s": 20.0, "rthmt": {**RAMP, "delay_compensation": True}})[2]
    print("delay compensation", {k: (base[k], comp[k]) for k in ("J1_ms", "J2_pct", "J3_pct")},
          base["lag_parts_ms"], comp["lag_parts_ms"])
    assert comp["lag_parts_ms"]["desired_to_command"] < base["lag_parts_ms"]["desired_to_command"] - 2.0
    assert comp["J1_ms"] < base["J1_ms"]


def test_friction_compensation_moves_decay_damping_towards_the_reference():
    table = {"duration_s": 16.0, "rthmt": {**RAMP, "waves": "none", "decay_release_m": 0.15}}
    plain = hybrid(table)[2]
    comp = hybrid({**table, "rthmt": {**table["rthmt"], "friction_compensation": True}})[2]
    ref = plain["reference_damping_ratio"]
    # the dry rig is near critically damped (thesis 8.1), the reference is not
    assert plain["damping_ratio"] > 0.6 > ref
    assert abs(comp["damping_ratio"] - ref) < abs(plain["damping_ratio"] - ref)


def test_link_chain_delay_is_the_hand_count():
    # the link model's phase delay at 1 Hz: the cycle-old surge (1 ms), the latency, the
    # round-up to the next cycle (0.5 ms with +-1 ms jitter), the 0-3 cycle hold (1.5 ms)
    from rthmt_mj.config import build
    from rthmt_mj.design.stability import link_response
    from rthmt_mj.scenario import Scenario

    s = build(Scenario, {"kind": "rthmt"})
    for latency in (0.002, 0.016):
        h = link_response(s, [1.0], latency)[0]
        delay_ms = -np.angle(h) / (2 * math.pi) * 1e3
        assert delay_ms == pytest.approx(1.0 + latency * 1e3 + 0.5 + 1.5, abs=0.3)
        assert abs(h) == pytest.approx(1.0, abs=0.01)


LONG_LATENCIES_S = (0.016, 0.032)
MODEL_AIM = 0.15  # the linear model's aim against the twin (docs/VALIDATION.md L-08, L-09)


def _twin_stability_map() -> dict:
    """The twin's critical masses from the study stability_map: its committed result when it
    matches today's code and inputs, else the study run now (slow, ~2 min). Never typed here:
    the old hand copy (8.56 kg at 16 ms, 2026-12-15) outlived the code that made it."""
    from rthmt_mj.study import find, load_result, run_study, stale_reasons
    from tests.fem_helpers import ROOT

    study = find("stability_map")
    result = load_result(study.name, ROOT)
    if stale_reasons(study, result, ROOT):
        import tempfile
        from pathlib import Path

        with tempfile.TemporaryDirectory() as tmp:
            result = run_study(study, ROOT, Path(tmp))
    return result["values"]


def test_linear_model_boundary_meets_the_twin_at_long_latencies():
    # the model's critical mass within 15 % of the twin's where the link delay dominates
    # (16 and 32 ms); at the short latencies the model and the twin differ more
    # (docs/VALIDATION.md L-09). The model is computed here, from the same scenario.
    from rthmt_mj.design.stability import critical_mass, fem_stiffness, link_response
    from rthmt_mj.scenario import load_scenario
    from rthmt_mj.shipped import SCENARIOS_DIR

    twin = {round(c["latency_s"], 6): c["twin_critical_mass_kg"]
            for c in _twin_stability_map()["critical_mass"]}
    s = load_scenario(SCENARIOS_DIR / "stability_map.toml", [])
    model = fem_stiffness(s, amplitude_full_m=s.map.stiffness_amplitude_full_m)
    got = {}
    for latency in LONG_LATENCIES_S:
        link = link_response(s, model["freqs_hz"], latency)
        got[latency] = critical_mass(s, model, latency, link=link)
        assert got[latency] == pytest.approx(twin[round(latency, 6)], rel=MODEL_AIM)
    assert got[0.032] > got[0.016]


def test_pullout_matches_the_static_restoring_curve(tmp_path):
    from rthmt_mj.record.run_dir import RunDir
    from rthmt_mj.procedures.rthmt import run_pullout
    from rthmt_mj.scenario import load_scenario
    from tests.fem_helpers import ROOT

    s = load_scenario(ROOT / "rthmt_mj" / "scenarios" / "pullout.toml",
                      ["pullout.max_offset_m=0.25", "duration_s=72"])
    m = run_pullout(s, RunDir(tmp_path / "run"))
    assert m["outcome"] == "completed"
    assert m["offsets_full_m"] == pytest.approx([7.5, 0.0, -7.5], abs=0.01)
    # issue: the restoring curve the pull-out records matches `rthmt fem restoring` within 1 %
    assert m["max_deviation"] < 0.01


def test_moordyn_backend_runs_the_loop_and_a_crashed_worker_trips_it():
    pytest.importorskip("moordyn")
    from rthmt_mj.config import build
    from rthmt_mj.loop.hybrid import HybridRun
    from rthmt_mj.scenario import Scenario

    s = build(Scenario, {"kind": "rthmt", "duration_s": 4.0, "fem": {"backend": "moordyn"},
                         "rthmt": RAMP, "reference": {"enabled": False}})
    run = HybridRun(s)
    t0 = run.fem.initialize()
    # MoorDyn's initial condition holds the lines' pretension (a silent IC failure is zero)
    assert np.linalg.norm(t0.reshape(-1, 3), axis=1).min() > 1e5
    killed = {}

    def hook(k, t):  # the worker dies mid-run, as on a segfault
        if t >= 3.0 and not killed:
            run.fem._proc.kill()
            killed["t"] = t

    run.cycle_hook = hook
    result = run.run()
    assert result.outcome == "tripped" and "link fault" in result.trip_cause
    assert "MoorDyn worker died" in result.fem_error
    assert 3.0 <= result.trip_time_s < 3.02
    assert result.drives_off_time_s is not None
    data = {k: np.asarray(v) for k, v in zip(CHANNELS, zip(*result.rows))}
    # up to the crash MoorDyn moored the carriage: a force that follows the waves
    before = (data["t_s"] > 2.5) & (data["t_s"] < 3.0)
    assert np.ptp(data["force_command_n"][before]) > 1.0
