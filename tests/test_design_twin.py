"""`rthmt design` against the twin and the stability map: the drive budget against a twin run
(tests/reference/design_twin_regular.json, studies/design_twin_reference.py), the
tracker's ripple in the surge the FEM is sent, the critical mass as the stability map's
model computes it, and the 2-DOF rig's lines per axis."""
import dataclasses
import json
import math

import numpy as np
import pytest

from rthmt_mj.config import build
from rthmt_mj.design import sensing
from rthmt_mj.design.check import design_check, motion_lines
from rthmt_mj.design.mooring import FemMooring, LinearMooring
from rthmt_mj.design.response import floater, forcing, respond
from rthmt_mj.design import stability
from rthmt_mj.scenario import Scenario, load_scenario
from tests.fem_helpers import ROOT

REFERENCE = ROOT / "tests" / "reference" / "design_twin_regular.json"
# The environmental drive of rthmt_regular: it follows the C.7 sine, outside the loop whose
# held force's 3-5 ms steps drive the mooring drive (docs/explanation/design-check.md), so the quick model's
# force (the spring's tension with its pre-elongation, the wagon's inertia, its friction
# against its motion) should hold there: its RMS is the preload's 20.3 N and the tension's
# k (x_e - x_c), x_e exact, x_c within the floater stroke's +11 % (a peak; 3 % of the RMS).
# When written: RMS -1 %, I2t -0 %. Bounds: 5 % on the RMS, 10 % on the I2t (its square).
RMS_REL = 0.05
I2T_REL = 0.10


def test_environmental_drive_budget_against_the_twin(tmp_path, monkeypatch):
    ref = json.loads(REFERENCE.read_text())
    for name, entries in ref["fem_cache"].items():  # the FEM's K as the check computed it
        (tmp_path / name).write_text(json.dumps(entries))
    monkeypatch.setenv("RTHMT_DESIGN_CACHE", str(tmp_path))
    s = load_scenario(ROOT / ref["scenario"])
    fl = floater(s)
    rsp = respond(s, fl, forcing(s, fl), FemMooring(s), s.design.forcing_points)
    lines = {ln.quantity: ln for ln in motion_lines(s, rsp, "")}
    twin = ref["twin"]
    i2t = lines["environmental drive I2t"]
    rms = float(i2t.note.split("RMS ")[1].split(" N")[0])
    assert rms == pytest.approx(twin["environmental drive RMS force"], rel=RMS_REL)
    assert i2t.value == pytest.approx(twin["environmental drive I2t"], rel=I2T_REL)
    # what the budget is made of: the strokes the twin had
    assert lines["environmental drive stroke"].value == pytest.approx(
        twin["environmental drive stroke"], rel=0.01)


def test_the_tracker_ripple_is_the_held_frames_through_the_filter():
    # a floater moving at constant speed v: the held frames are a staircase, its ripple a
    # sawtooth of v / f_frame peak to peak, whose fundamental v / (pi f_frame) passes the
    # first-order filter as 1 / |1 + i f_frame / f_c|
    s = build(Scenario, {"kind": "rthmt", "rig": {"model": "hull_in_water.xml"},
                         "tracking": {"sensor": "tracking", "noise_mm": 0.0}})
    v, f_frame, f_c = 0.05, s.tracking.frame_rate_hz, s.tracking.filter_cutoff_hz
    t = np.arange(0.0, 8.0, 0.001)
    r = sensing.ripple_m(s, t, v * t)
    keep = (t > 2.0) & (t < 6.0)
    w = 2 * math.pi * f_frame
    basis = np.column_stack([np.sin(w * t[keep]), np.cos(w * t[keep]), np.ones(keep.sum())])
    a, b, mean = np.linalg.lstsq(basis, r[keep], rcond=None)[0]
    expected = v / (math.pi * f_frame) / abs(1 + 1j * f_frame / f_c)
    assert math.hypot(a, b) == pytest.approx(expected, rel=0.05)
    assert abs(mean) < 0.05 * v / f_frame  # the mean delay is taken out with the smooth path
    encoder = dataclasses.replace(s, tracking=dataclasses.replace(s.tracking, sensor="encoder"))
    assert not np.any(sensing.ripple_m(encoder, t, v * t))


def _mooring(s, axis):
    return LinearMooring(60.0, 300.0)  # the delayed dashpot runs a light carriage away


def _critical(got, quantity):
    return float(got[quantity]["note"].split("critical ")[1].split(" kg")[0])


def test_critical_mass_is_the_stability_maps_model():
    # with friction and the sine: the friction's damping from the carriage's own wave
    # velocity at its own amplitude, solved with the mass, as `rthmt run stability_map` does
    s = build(Scenario, {"kind": "rthmt", "duration_s": 30.0,
                         "rthmt": {"waves": "sine", "wave_period_s": 5.0},
                         "design": {"band_points": 8}})
    got = {ln["quantity"]: ln for ln in design_check(s, _mooring)["lines"]}
    freqs = np.geomspace(0.5, 20.0, 8)
    K = _mooring(s, "x").dynamic(freqs, 0.1)
    kw = _mooring(s, "x").dynamic([1 / 5.0], 0.1)[0]
    amps = list(stability.WAVE_AMPLITUDES_FULL_M)
    model = {"freqs_hz": list(freqs), "k_real_n_per_m": list(K.real),
             "k_imag_n_per_m": list(K.imag),
             "k_wave_table": {"amplitude_full_m": amps, "k_real_n_per_m": [kw.real] * 5,
                              "k_imag_n_per_m": [kw.imag] * 5}}
    expected = stability.critical_mass(s, model, s.link.latency_s)  # run_stability_map's call
    assert _critical(got, "floater mass / critical mass") == pytest.approx(expected, rel=2e-3)
    # the check's own predicted velocity would give another mass: the comparison can tell
    v_design = 0.5 * stability.wave_velocity_m_per_s(s, model)
    other = stability.critical_mass(s, model, s.link.latency_s, friction_velocity_m_per_s=v_design)
    assert abs(other - expected) > 0.02 * expected


def test_2dof_stability_lines_per_axis_with_its_yoke_and_its_share_of_the_sine():
    s = build(Scenario, {"kind": "rthmt_2dof", "duration_s": 20.0,
                         "rig": {"package": str(ROOT / "rthmt_mj" / "rigs" / "2dof"), "friction_kinetic_n": 2.0},
                         "rthmt": {"waves": "sine", "wave_heading_deg": 30.0},
                         "design": {"band_points": 8}})
    got = {ln["quantity"]: ln for ln in design_check(s, _mooring)["lines"]}
    freqs = np.geomspace(0.5, 20.0, 8)
    K = _mooring(s, "x").dynamic(freqs, 0.1)
    kw = _mooring(s, "x").dynamic([1 / s.rthmt.wave_period_s], 0.1)[0]
    model = {"freqs_hz": list(freqs), "k_real_n_per_m": list(K.real),
             "k_imag_n_per_m": list(K.imag),
             "k_wave_table": {"amplitude_full_m": list(stability.WAVE_AMPLITUDES_FULL_M),
                              "k_real_n_per_m": [kw.real] * 5, "k_imag_n_per_m": [kw.imag] * 5}}
    yoke = 1.0  # rthmt_mj/rigs/2dof/model/rig_2dof.xml: each axis' yoke, 1 kg
    for axis, share in (("surge", math.cos(math.pi / 6)), ("sway", 0.5)):
        one = dataclasses.replace(
            s, rig=dataclasses.replace(s.rig, carriage_mass_kg=s.rig.carriage_mass_kg + yoke),
            rthmt=dataclasses.replace(s.rthmt, wave_amplitude_counts=3.0e6 * share))
        q = f"floater mass / critical mass ({axis})"
        assert _critical(got, q) == pytest.approx(
            stability.critical_mass(one, model, one.link.latency_s), rel=2e-3)
        assert f"floater {s.rig.carriage_mass_kg + yoke:.4g} kg" in got[q]["note"]
        crit = _critical(got, q)
        assert crit > 0  # the dashpot runs the lighter carriages away on both axes
        assert got[q]["value"] == pytest.approx((s.rig.carriage_mass_kg + yoke) / crit, rel=2e-3)
    # the sine's share matters: with the whole amplitude sway would be surge's
    full = dataclasses.replace(
        s, rig=dataclasses.replace(s.rig, carriage_mass_kg=s.rig.carriage_mass_kg + yoke))
    whole = stability.critical_mass(full, model, full.link.latency_s)
    assert abs(_critical(got, "floater mass / critical mass (sway)") - whole) > 0.03 * whole
