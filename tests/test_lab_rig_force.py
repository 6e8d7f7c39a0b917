"""A lab's own force-controlled rig (issue 29): tests/packages/forcesled, written by hand (not
the thesis' rig with the force concept put on): a 20 kg sled, ONE linear forcer in torque
mode on the -x side joined by a load link with a load cell, no spring, no wave maker, its own
MJCF, ST (a PI force loop on the cell), I/O map and names, a DINT encoder of 20 um, at 1:30.
Through rig check, a decay under RTHMT, the design check, the load-tracking qualification,
the TwinCAT export and the ADS bridge."""
from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from rthmt_mj.rig.package import load_package
from rthmt_mj.rig_check import check_package
from rthmt_mj.shipped import DECKS_DIR

FORCESLED = Path(__file__).parent / "packages" / "forcesled"
CLI = [sys.executable, "-m", "rthmt_mj.cli"]


def scenario(tmp_path: Path, kind: str = "rthmt", package: Path = FORCESLED, extra: str = "",
             name: str = "s.toml") -> Path:
    shutil.copy(DECKS_DIR / "asgard_b_2line.txt", tmp_path / "deck.txt")
    path = tmp_path / name
    path.write_text(f'kind = "{kind}"\nduration_s = 6.0\n[rig]\npackage = "{package}"\n'
                    '[fem]\ndeck = "deck.txt"\n[rthmt]\nwaves = "none"\ndecay_release_m = 0.05\n'
                    'decay_pull_s = 1.0\nrampstep_cycles = 100\n' + extra)
    return path


def test_the_force_sled_passes_rig_check():
    assert check_package(FORCESLED) == []
    p = load_package(FORCESLED)
    assert p.actuation == "force"
    assert [(d.name, d.model, d.side) for d in p.drives] == [("forcer", "force", -1.0)]


def test_a_position_drive_without_an_integrator_is_named_by_rig_check(tmp_path):
    """A position drive's actuator carries its reference as MuJoCo's activation (dyntype
    "integrator"); a lab's MJCF without one is refused naming the drive's actuator (it was
    an IndexError deep in a run)."""
    pkg = tmp_path / "noint"
    shutil.copytree(FORCESLED.parent / "sled", pkg)
    xml = pkg / "model" / "sled.xml"
    xml.write_text(xml.read_text().replace('dyntype="integrator" ', ""))
    problems = check_package(pkg)
    assert any("drives[0].actuator" in p and "integrator" in p for p in problems), problems


# With the force's sign right the achieved force (the link's true tension on the sled)
# follows the FEM's command at the force loop's lag and the link's ringing: correlation
# above 0.9 (0.93 measured when written); a sign error puts it in anti-phase (near -1) or
# trips the run. J2 of a sign error is above 100 % (the error's RMS at least the command's).
CORR_RIGHT_SIGN_MIN = 0.9
J2_WRONG_SIGN_MIN_PCT = 100.0


def _decay(tmp_path, package=FORCESLED):
    from rthmt_mj.record.timeseries import read_timeseries
    from rthmt_mj.run import run_file

    path, summary = run_file(scenario(tmp_path, package=package), out_dir=tmp_path / "runs",
                             report=False)
    return read_timeseries(path).to_pydict(), summary


def test_the_force_sleds_decay_applies_the_fems_force_with_its_sign(tmp_path):
    t, summary = _decay(tmp_path)
    assert summary["outcome"] == "completed", summary
    after = np.asarray(t["t_s"]) > 1.7  # released (0.6 s pull start + 1 s pull + hold)
    cmd = np.asarray(t["force_command_n"])[after]
    got = np.asarray(t["force_achieved_n"])[after]
    assert np.std(cmd) > 0.5  # the decay asks for newtons, not noise
    assert np.corrcoef(cmd, got)[0, 1] > CORR_RIGHT_SIGN_MIN
    # the achieved force is the link's tension towards the forcer's side (-x)
    tension = np.asarray(t["spring_left_n"])[after]
    np.testing.assert_allclose(got, -tension, atol=1e-9)
    assert summary["rig_package"]["drives"] == [
        {"name": "forcer", "role": "mooring", "axis": "x", "side": -1}]


def test_a_sign_error_in_the_force_loop_is_seen(tmp_path):
    pkg = tmp_path / "wrong"
    shutil.copytree(FORCESLED, pkg)
    st = pkg / "plc" / "ForceSledMain.st"
    st.write_text(st.read_text().replace("fTensionSet_N := -GVL_FSled.fCmd_N;",
                                         "fTensionSet_N := GVL_FSled.fCmd_N;"))
    _, summary = _decay(tmp_path, package=pkg)
    m = summary["metrics"]
    assert summary["outcome"] != "completed" or m["J2_pct"] > J2_WRONG_SIGN_MIN_PCT, m


def test_the_design_check_describes_a_forcer_not_a_spring(tmp_path):
    """No spring lines for a forcer on a load link (no linear range, no springs / mooring
    stiffness: there is no spring on the axis), its peak force what the link holds: the
    mooring force. Against the twin's decay: the design's linear response leaves out the
    link's ringing and the forcer's friction, so its peak force is below the twin's and
    within half of it (a forcer read as the thesis' 60.9 N/m spring holding 0.435 m gave
    21.2 N, 2.5x the twin's)."""
    from rthmt_mj.design.check import design_check
    from rthmt_mj.scenario import load_scenario

    r = design_check(load_scenario(scenario(tmp_path)))
    lines = {ln["quantity"]: ln for ln in r["lines"]}
    assert not any("spring" in q for q in lines), list(lines)
    peak = lines["mooring drive peak force"]
    assert "load link tension" in peak["note"]
    t, _ = _decay(tmp_path)
    twin_peak = float(np.max(np.abs(np.asarray(t["spring_left_n"])[np.asarray(t["t_s"]) > 1.7])))
    assert 0.5 * twin_peak < peak["value"] < 1.5 * twin_peak, (peak["value"], twin_peak)


def test_the_force_sleds_load_tracking_holds_the_force_at_low_frequency(tmp_path):
    """The qualification test on the held sled through the package's own link symbols: the
    PI loop's integral makes the slow force exact (gain 1 within 1 % at 0.05 Hz)."""
    from rthmt_mj.run import run_file

    _, summary = run_file(scenario(tmp_path, kind="load_tracking"), out_dir=tmp_path / "lt",
                          report=False)
    assert summary["outcome"] == "completed", summary
    bode = summary["metrics"]["bode"]
    assert bode[0]["frequency_hz"] <= 0.1
    assert bode[0]["true_gain"] == pytest.approx(1.0, abs=0.01)


def test_the_force_sleds_plc_exports_for_twincat(tmp_path):
    r = subprocess.run([*CLI, "plc", "export", "--rig", str(FORCESLED), "--to",
                        str(tmp_path / "tc")], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    pous = {p.name for p in (tmp_path / "tc" / "POUs").iterdir()}
    assert "ForceSledMain.TcPOU" in pous
    links = (tmp_path / "tc" / "RigPLC_io_links.csv").read_text()
    assert "fCell_N" in links and "nForcerSet" in links


def test_the_force_sled_runs_behind_the_ads_bridge(tmp_path):
    """Twin + `rthmt bridge SCENARIO` over loopback TCP: the bridge reads the package's own
    clock and end flag, couples its one DOF, and the run completes."""
    from tcp_ports import free_loopback

    ip = free_loopback(48898)
    path = scenario(tmp_path)
    twin = subprocess.Popen([*CLI, "twin", str(path), "--out", str(tmp_path / "twin"),
                             "--no-report", "--ip", ip, "--set", "duration_s=6",
                             "--set", "reference.enabled=false",
                             "--set", "rthmt.watchdog_cycles=200"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    bridge = subprocess.run([*CLI, "bridge", str(path), "--ams-net-id", "127.0.0.1.1.1",
                             "--ip", ip, "--json-out", str(tmp_path / "bridge.json")],
                            capture_output=True, text=True, timeout=180)
    assert bridge.returncode == 0, bridge.stderr[-2000:]
    assert twin.wait(timeout=60) == 0, twin.stderr.read()[-2000:]
    stats = json.loads((tmp_path / "bridge.json").read_text())
    assert stats["dofs"] == 1 and stats["run_ended_by_plc"] and stats["steps"] > 300
    summary = json.loads((tmp_path / "twin" / "summary.json").read_text())
    assert summary["outcome"] == "completed"
    assert summary["rig_package"]["name"] == "forcesled"


@pytest.mark.parametrize("edit, key", [
    (('actuation = "force"', 'actuation = "cable"'), "actuation"),
    (('actuation = "force"\n', ""), "drives[0].model"),
    (('model = "force"\n', ""), "actuation"),
])
def test_a_forcer_and_the_packages_actuation_must_agree(tmp_path, edit, key):
    """A forcer without actuation = "force" (it would run as a position drive), a force rig
    without a forcer, and a lab's own cable rig (not run yet) are refused naming the key."""
    pkg = tmp_path / "edited"
    shutil.copytree(FORCESLED, pkg)
    toml = pkg / "rig.toml"
    text = toml.read_text()
    assert edit[0] in text
    toml.write_text(text.replace(edit[0], edit[1], 1))
    problems = check_package(pkg)
    assert len(problems) == 1 and f"key '{key}'" in problems[0], problems
