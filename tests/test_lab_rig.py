"""A lab's own rig judged as the lab's (issue 29): tests/packages/sled, written by hand (not a
copy of a shipped package): a 25 kg sled, ONE coil spring to ONE position servo on the +x
side, no wave maker, its own MJCF, ST, I/O map and names, a DINT encoder of 10 um counting
up, at 1:25. Everything that judges its runs reads the package."""
from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from rthmt_mj.config import ConfigError
from rthmt_mj.rig.package import load_package
from rthmt_mj.rig_check import check_package
from rthmt_mj.shipped import DECKS_DIR

SLED = Path(__file__).parent / "packages" / "sled"


def sled_scenario(tmp_path: Path, extra: str = "", package: Path = SLED, name="s.toml",
                  rig: str = "") -> Path:
    shutil.copy(DECKS_DIR / "asgard_b_2line.txt", tmp_path / "deck.txt")
    path = tmp_path / name
    path.write_text(f'kind = "rthmt"\nduration_s = 5.0\n[rig]\npackage = "{package}"\n{rig}'
                    '[fem]\ndeck = "deck.txt"\n[rthmt]\nwaves = "none"\ndecay_release_m = 0.05\n'
                    'decay_pull_s = 1.0\nrampstep_cycles = 100\n' + extra)
    return path


def test_the_sled_passes_rig_check():
    assert check_package(SLED) == []
    p = load_package(SLED)
    assert [(d.name, d.side, d.role) for d in p.drives] == [("servo", 1.0, "mooring")]
    assert p.coupled[0].encoder_type == "DINT" and p.coupled[0].encoder_sign == 1


def test_the_sleds_encoder_and_spring_are_the_packages(tmp_path):
    """Its encoder counts up in 10 um (DINT), its spring is the package's 120 N/m, and one
    spring on +x pulls the sled towards +x."""
    from rthmt_mj.rig.concepts import make_rig
    from rthmt_mj.scenario import load_scenario

    # no start scatter: the sled starts at home, its coil at its natural length
    s = load_scenario(sled_scenario(tmp_path, rig="start_position_scatter_m = 0.0\n"))
    rig = make_rig(s, load_package(SLED), s.cycle_s)
    assert rig.spring_tensions_n[0] == pytest.approx(0.0, abs=1e-6)
    assert rig.model.springs[0].stiffness_n_per_m == 120.0
    rig.place_carriage(rig.carriage_zero_m + 0.0123)
    assert rig.inputs["sled_enc"] == 1230  # 12.3 mm of 10 um counts, counting up
    # the sled moved 12.3 mm towards the servo: the coil is 12.3 mm shorter, pushes the sled
    # back towards -x: 120 N/m x 12.3 mm
    assert rig.spring_tensions_n[0] == pytest.approx(-120.0 * 0.0123, rel=1e-3)
    assert rig.force_on_carriage_n()[0] == pytest.approx(-120.0 * 0.0123, rel=1e-3)


def test_a_slack_spring_does_not_push(tmp_path):
    from rthmt_mj.rig.concepts import make_rig
    from rthmt_mj.scenario import load_scenario

    pkg = tmp_path / "slack"
    shutil.copytree(SLED, pkg)
    toml = pkg / "rig.toml"
    toml.write_text(toml.read_text().replace("spring_preelongation_m = 0.0\n",
                                             "spring_preelongation_m = 0.0\nspring_slack = true\n"))
    s = load_scenario(sled_scenario(tmp_path, package=pkg,
                                    rig="start_position_scatter_m = 0.0\n"))
    rig = make_rig(s, load_package(pkg), s.cycle_s)
    rig.place_carriage(rig.carriage_zero_m + 0.0123)  # the coil compressed
    assert rig.spring_tensions_n[0] == 0.0
    rig.cycle({"servo_ctrl": 0, "servo_set": 0})
    assert rig.spring_tensions_n[0] == 0.0  # MuJoCo's spring does not push either
    rig.place_carriage(rig.carriage_zero_m - 0.01)  # stretched: it pulls as before
    assert rig.spring_tensions_n[0] == pytest.approx(1.2, rel=1e-3)


# a sign error puts the spring's force in anti-phase with the command: J2 near 200 % (the
# error's RMS twice the command's); with the sign right the error is the servo's and the
# link's lag at the decay's ~0.4 Hz, a few percent. The bound separates the two with margin.
J2_RIGHT_SIGN_MAX_PCT = 25.0
J2_WRONG_SIGN_MIN_PCT = 100.0


def test_the_sleds_recorded_force_and_criteria_have_the_right_sign(tmp_path):
    from rthmt_mj.record.timeseries import read_timeseries
    from rthmt_mj.run import run_file

    path, summary = run_file(sled_scenario(tmp_path), out_dir=tmp_path / "runs", report=False)
    assert summary["outcome"] == "completed", summary
    m = summary["metrics"]
    t = read_timeseries(path).to_pydict()
    after = np.asarray(t["t_s"]) > 1.0
    cmd = np.asarray(t["force_command_n"])[after]
    got = np.asarray(t["force_achieved_n"])[after]
    assert np.corrcoef(cmd, got)[0, 1] > 0.95
    assert m["J2_pct"] < J2_RIGHT_SIGN_MAX_PCT
    assert m["J1_ms"] is not None and m["J1_ms"] >= 0.0
    # the summary names the rig's drives as the package does
    assert summary["rig_package"]["drives"] == [
        {"name": "servo", "role": "mooring", "axis": "x", "side": 1}]


def test_a_sign_error_in_the_labs_st_is_seen_by_the_criteria(tmp_path):
    from rthmt_mj.run import run_file

    pkg = tmp_path / "wrong"
    shutil.copytree(SLED, pkg)
    st = pkg / "plc" / "SledMain.st"
    st.write_text(st.read_text().replace("+ GVL_Sled.fCmd_N / fCoilK", "- GVL_Sled.fCmd_N / fCoilK"))
    _, summary = run_file(sled_scenario(tmp_path, package=pkg), out_dir=tmp_path / "runs",
                          report=False)
    m = summary["metrics"]
    assert summary["outcome"] != "completed" or m["J2_pct"] > J2_WRONG_SIGN_MIN_PCT, m


def test_the_design_check_describes_the_sleds_one_drive_and_one_spring(tmp_path):
    from rthmt_mj.design.check import design_check
    from rthmt_mj.scenario import load_scenario

    r = design_check(load_scenario(sled_scenario(tmp_path)))
    names = [ln["quantity"] for ln in r["lines"]]
    assert not any("environmental" in n for n in names), names
    assert "mooring drive stroke" in names and "mooring spring length" in names
    stiff = next(ln for ln in r["lines"] if ln["quantity"].startswith("springs / mooring"))
    assert "springs 120 N/m" in stiff["note"]
    assert stiff["key"]
    limits = {ln["quantity"]: ln["key"] for ln in r["lines"]}
    assert limits["mooring drive stroke"] == "drive.software_limit_left_m"


def test_a_pullout_needs_the_packages_pullout_mode(tmp_path):
    from rthmt_mj.scenario import load_scenario

    path = sled_scenario(tmp_path)
    path.write_text(path.read_text().replace('kind = "rthmt"', 'kind = "pullout"'))
    with pytest.raises(ConfigError, match=r"rig.toml: key 'link.pullout'"):
        load_scenario(path)


def test_a_broken_io_map_is_refused_before_a_run_folder_exists(tmp_path):
    import subprocess
    import sys

    pkg = tmp_path / "broken"
    shutil.copytree(SLED, pkg)
    io = pkg / "plc" / "sled_io.toml"
    io.write_text(io.read_text().replace('"SledMain.nSledCounts"', '"SledMain.nSledCount"'))
    r = subprocess.run([sys.executable, "-m", "rthmt_mj.cli", "run",
                        str(sled_scenario(tmp_path, package=pkg)), "--out",
                        str(tmp_path / "runs")], capture_output=True, text=True)
    assert r.returncode == 2, r.stdout + r.stderr
    assert "sled_io.toml: key 'inputs.SledMain.nSledCount'" in r.stderr
    assert "Traceback" not in r.stderr
    assert not (tmp_path / "runs").exists()


def test_a_wave_force_on_a_rig_without_a_wave_maker_is_refused_by_key(tmp_path):
    """rthmt.wave_force_amplitude_n becomes the environmental drive's stroke through its own
    spring; the sled has no such drive: refused, naming the key (not the thesis' spring)."""
    from rthmt_mj.scenario import load_scenario

    path = sled_scenario(tmp_path, "wave_force_amplitude_n = 5.0\n")
    with pytest.raises(ConfigError) as err:
        load_scenario(path)
    assert "no environmental drive" in str(err.value)
    assert "rthmt.wave_force_amplitude_n" in str(err.value)


def test_the_wave_force_goes_through_the_environmental_spring_of_the_package(tmp_path):
    """On the dry rig the environmental spring's own stiffness (from the package's spring
    values over rig.spring_*) turns the force into counts: F / (k_env x bit)."""
    from rthmt_mj.scenario import load_scenario

    path = tmp_path / "dry.toml"
    path.write_text('kind = "rthmt"\n[rig]\nspring_stiffness_n_per_m = 50.0\n'
                    '[rthmt]\nwave_force_amplitude_n = 10.0\n')
    s = load_scenario(path)
    assert s.rthmt.wave_amplitude_counts == pytest.approx(10.0 / (50.0 * s.drive.position_bit_m))


# ---------------------------------------------------------------- what rig check sees
# (a lab's review, issue 29: each of these passed rig check and ran with wrong forces)
def _edited(tmp_path, package, path, old, new, name="edited"):
    pkg = tmp_path / name
    shutil.copytree(package, pkg)
    f = pkg / path
    text = f.read_text()
    assert old in text, (path, old)
    f.write_text(text.replace(old, new, 1))
    return pkg


def test_a_spring_on_the_floater_that_no_drive_names_is_refused(tmp_path):
    """A coil from the sled to the frame is in the MJCF but in no [[drives]] entry: the
    twin records and judges the drives' springs only, so the run would leave it out."""
    pkg = _edited(tmp_path, SLED, "model/sled.xml", "  </tendon>",
                  '    <spatial name="anchor" stiffness="200" springlength="0.2">\n'
                  '      <site site="sled_hook"/>\n      <site site="frame_eye"/>\n'
                  '    </spatial>\n  </tendon>')
    xml = pkg / "model" / "sled.xml"
    xml.write_text(xml.read_text().replace(
        '<geom name="rail"', '<site name="frame_eye" pos="0.45 0 0" size="0.01"/>\n'
        '    <geom name="rail"', 1))
    problems = check_package(pkg)
    assert any("key 'drives'" in p and "'anchor'" in p and "no [[drives]]" in p
               for p in problems), problems


def test_a_drive_whose_spring_is_not_hooked_to_it_is_refused():
    from rthmt_mj.rig_check import Checker

    gantry = Path(__file__).parent / "packages" / "gantry"
    p = load_package(gantry)
    import dataclasses

    drives = [dataclasses.replace(p.drives[0], spring=p.drives[1].spring), *p.drives[1:]]
    c = Checker(dataclasses.replace(p, drives=drives))
    c.model()
    assert any("drives[0].spring" in x and "not hooked" in x for x in c.problems), c.problems


def test_an_encoder_wired_to_a_variable_of_another_type_is_refused(tmp_path):
    pkg = _edited(tmp_path, SLED, "rig.toml", 'encoder_type = "DINT"', 'encoder_type = "UINT"')
    problems = check_package(pkg)
    assert any("inputs.SledMain.nSledCounts" in p and "counts as UINT" in p
               for p in problems), problems


def test_an_encoder_counting_against_the_sts_reading_is_refused(tmp_path):
    """encoder_sign = -1 while the sled's ST reads up-counts: the PLC's surge moves against
    the floater (the run would apply the force with its sign inverted)."""
    pkg = _edited(tmp_path, SLED, "rig.toml", "encoder_sign = 1", "encoder_sign = -1")
    problems = check_package(pkg)
    assert any("coupled[0].encoder_sign" in p for p in problems), problems


def test_a_stale_st_default_of_a_constant_is_warned_of(tmp_path, capsys):
    pkg = _edited(tmp_path, SLED, "plc/SledMain.st", "fCoilK : LREAL := 120.0;",
                  "fCoilK : LREAL := 100.0;")
    capsys.readouterr()
    assert check_package(pkg) == []  # the twin runs with the package's 120 N/m
    err = capsys.readouterr().err
    assert "SledMain.fCoilK = 100" in err and "spring.servo.stiffness_n_per_m = 120" in err
