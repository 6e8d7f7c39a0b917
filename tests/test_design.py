"""`rthmt design`: the lines on a hand-computable rig (a linear spring for the mooring), a
scenario that must fail, and bad input. No FEM: design.mooring.LinearMooring stands in."""
import dataclasses
import math

import numpy as np
import pytest

from rthmt_mj.cli import main
from rthmt_mj.config import build
from rthmt_mj.design.check import FAIL, PASS, WARN, design_check
from rthmt_mj.design.mooring import LinearMooring
from rthmt_mj.design.response import floater, forcing, respond
from rthmt_mj.scenario import Scenario, load_scenario
from tests.fem_helpers import ROOT

K0_N_PER_M = 60.0  # the mooring, a linear spring with a dashpot (hand-computable)
C0_N_S_PER_M = 10.0  # damping ratio 10 / (2 sqrt(60 x 15)) = 0.17: the start transient dies
DAMPED_N_S_PER_M = 300.0
AMP_TOL = 0.02  # the drive's loops and the loop delay against ideal tracking, at 0.2 Hz


def scenario(**rthmt):
    table = {"kind": "rthmt", "duration_s": 40.0,
             "rig": {"friction_kinetic_n": 0.0, "friction_static_n": 0.0},
             "rthmt": {"waves": "sine", "wave_period_s": 5.0, **rthmt},
             "design": {"band_points": 8}}
    return build(Scenario, table)


def linear(s, axis):
    return LinearMooring(K0_N_PER_M, C0_N_S_PER_M)


def lines_of(s, factory=linear):
    return {ln["quantity"]: ln for ln in design_check(s, factory)["lines"]}


def test_steady_response_is_the_hand_formula():
    # x_c = k2 a_e / (K0 + i w c0 - m w^2) and x_d = (k1 + k2 - K0 - i w c0) / k1 x_c when
    # the mooring drive tracks its set point (thesis 8.3: it softens the springs)
    s = scenario(wave_amplitude_counts=1.0e6)  # a_e = 0.1 m
    fl = floater(s)
    rsp = respond(s, fl, forcing(s, fl), LinearMooring(K0_N_PER_M, C0_N_S_PER_M))
    k, m, a = 60.9, 15.0, 0.1
    w = 6.28 / 5.0  # EnvironmentalForcing's 6.28 for 2 pi
    z = K0_N_PER_M + 1j * w * C0_N_S_PER_M
    xc = k * a / abs(z - m * w * w)
    xd = abs(2 * k - z) / k * xc
    last = rsp.t_s > s.duration_s - 10.0  # two periods, 30 s after the start
    assert np.max(np.abs(rsp.floater_m[last])) == pytest.approx(xc, rel=AMP_TOL)
    assert np.max(np.abs(rsp.mooring_drive_m[last])) == pytest.approx(xd, rel=AMP_TOL)
    assert np.max(np.abs(rsp.env_drive_m)) == pytest.approx(a, rel=1e-3)


def test_lines_on_the_hand_case():
    s = scenario(wave_amplitude_counts=1.0e6)
    got = lines_of(s)
    stiff = got["springs / mooring stiffness"]
    assert stiff["value"] == pytest.approx(121.8 / K0_N_PER_M) and stiff["status"] == WARN
    assert got["environmental drive stroke"]["value"] == pytest.approx(0.1, rel=1e-3)
    assert got["environmental drive stroke"]["status"] == PASS
    # the floater's peak is the start transient's or the steady amplitude, never below it
    xc = 60.9 * 0.1 / abs(K0_N_PER_M + 1j * 1.256 * C0_N_S_PER_M - 15 * 1.256 ** 2)
    assert xc * (1 - AMP_TOL) < got["floater stroke"]["value"] < 1.6 * xc
    assert got["friction / mooring force"]["value"] == 0.0
    # I2t: (RMS / continuous)^2 (1 - exp(-T / tau)), the RMS at least the springs' preload
    theta = got["mooring drive I2t"]["value"]
    preload = 60.9 * 0.3335
    assert theta >= (preload / 287.0) ** 2 * (1 - math.exp(-40 / 71.0)) * 0.99
    assert got["floater mass / critical mass"]["status"] in (PASS, WARN, FAIL)


def test_delay_margin_is_where_the_critical_mass_meets_the_floater():
    from rthmt_mj.design import stability

    # a dashpot of 300 N s/m: the delayed damping force is what runs the loop away
    s = scenario(wave_amplitude_counts=1.0e6)
    got = lines_of(s, lambda s, axis: LinearMooring(K0_N_PER_M, DAMPED_N_S_PER_M))
    margin_s = got["delay margin"]["value"] * 1e-3
    assert 0 < margin_s < 0.5
    freqs = np.geomspace(0.5, 20.0, s.design.band_points)
    K = LinearMooring(K0_N_PER_M, DAMPED_N_S_PER_M).dynamic(freqs, 0.1)
    model = {"freqs_hz": list(freqs), "k_real_n_per_m": list(K.real),
             "k_imag_n_per_m": list(K.imag)}
    H = stability.link_response(s, freqs, s.link.latency_s)
    w = 2 * math.pi * freqs
    before = stability.critical_mass(s, model, link=H * np.exp(-1j * w * (margin_s - 0.002)))
    after = stability.critical_mass(s, model, link=H * np.exp(-1j * w * (margin_s + 0.002)))
    assert before < 15.0 <= after


def test_springs_much_softer_than_the_mooring_fail():
    s = scenario(wave_amplitude_counts=2.0e5)
    s = dataclasses.replace(s, rig=dataclasses.replace(s.rig, spring_stiffness_n_per_m=5.0))
    got = lines_of(s)
    assert got["springs / mooring stiffness"]["status"] == FAIL
    assert got["springs / mooring stiffness"]["value"] == pytest.approx(10.0 / K0_N_PER_M)
    assert design_check(s, linear)["status"] == FAIL


def test_a_drive_stroke_beyond_its_limit_fails():
    # a soft mooring: the mooring drive must move (k1 + k2 - K) / k1 = 1.9 x the floater
    s = scenario(wave_amplitude_counts=3.0e6)
    got = lines_of(s, lambda s, axis: LinearMooring(6.0, 20.0))
    assert got["mooring drive stroke"]["value"] > 0.4
    assert got["mooring drive stroke"]["status"] == FAIL
    assert got["floater stroke"]["status"] == FAIL


def test_sine_force_keys_set_the_drive_counts(tmp_path):
    f = tmp_path / "s.toml"
    f.write_text('kind = "rthmt"\n[rthmt]\nwave_force_amplitude_n = 18.27\n')
    s = load_scenario(f)
    assert s.rthmt.wave_amplitude_counts == pytest.approx(3.0e6, rel=1e-3)
    f.write_text('kind = "rthmt"\n[rthmt]\nwave_force_amplitude_full_n = %r\n' % (18.27 * 34 ** 3))
    assert load_scenario(f).rthmt.wave_amplitude_counts == pytest.approx(3.0e6, rel=1e-3)


@pytest.mark.parametrize("text, key", [
    ('[rthmt]\nwave_force_amplitude_n = 30.0\n', "rthmt.wave_force_amplitude_n"),
    ('[rthmt]\nwave_force_amplitude_n = 5.0\nwave_amplitude_counts = 1e6\n',
     "rthmt.wave_amplitude_counts"),
    ('[design]\nstiffness_ratio_warn = 0.5\n', "design.stiffness_ratio_warn"),
    ('[design]\nband_points = 1\n', "design.band_points"),
])
def test_bad_input_is_one_line_naming_the_key(tmp_path, capsys, text, key):
    f = tmp_path / "bad.toml"
    f.write_text('kind = "rthmt"\n' + text)
    assert main(["design", str(f)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and key in err and str(f) in err


def test_a_missing_deck_is_one_line(capsys):
    path = ROOT / "rthmt_mj" / "scenarios" / "rthmt_regular.toml"
    assert main(["design", str(path), "--set", "fem.deck=no_such_deck.txt"]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "fem.deck" in err and "not found" in err


def test_cli_exit_code_8_on_a_failed_line_and_json(capsys):
    # a drive sine beyond the left drive's software limit (0.41 > 0.4 m, inside the switches)
    path = ROOT / "rthmt_mj" / "scenarios" / "drive_sine.toml"
    assert main(["design", str(path), "--set", "sine.amplitude_m=0.41", "--json"]) == 8
    import json

    out = json.loads(capsys.readouterr().out)
    assert out["status"] == FAIL
    assert {ln["quantity"]: ln["status"] for ln in out["lines"]}["left drive stroke"] == FAIL
    assert main(["design", str(path)]) == 0


def test_2dof_lines_per_axis_split_the_sine_by_its_heading():
    # the 2-DOF package named as load_scenario names it for kind rthmt_2dof (build does not)
    s = build(Scenario, {"kind": "rthmt_2dof", "duration_s": 20.0,
                         "rig": {"package": str(ROOT / "rthmt_mj" / "rigs" / "2dof")},
                         "rthmt": {"waves": "sine", "wave_heading_deg": 30.0},
                         "design": {"band_points": 8}})
    got = lines_of(s)
    a = 3.0e6 * 1e-7
    assert got["environmental drive stroke (surge)"]["value"] == pytest.approx(a * math.cos(math.pi / 6), rel=1e-3)
    assert got["environmental drive stroke (sway)"]["value"] == pytest.approx(a * 0.5, rel=1e-3)
    assert "floater mass / critical mass (sway)" in got


def test_a_pullout_design_is_the_stiffness_over_its_offsets_without_a_loop():
    """A pull-out holds the carriage (rthmt.run_s = 1e9: the drive never follows): its design
    check is the springs against the mooring over the offsets it pulls to, and it does not
    identify a loop that never closes (which sized a run of 1e9 s: a MemoryError)."""
    from rthmt_mj.scenario import load_scenario
    from rthmt_mj.shipped import SCENARIOS_DIR

    r = design_check(load_scenario(SCENARIOS_DIR / "pullout.toml"))
    assert [ln["quantity"] for ln in r["lines"]] == ["springs / mooring stiffness"]
