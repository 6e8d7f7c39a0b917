"""Issue 18: the force-controlled drive and the cable-driven winch pair as rig packages
(rigs/force, rigs/cable), their ST force loop, and the two qualification tests. Short runs."""
from __future__ import annotations

import functools
from pathlib import Path

import mujoco
import numpy as np
import pytest

from rthmt_mj.procedures.qualification import run_disturbance_rejection, run_load_tracking
from rthmt_mj.plc.runtime import PLC
from rthmt_mj.rig.concepts import CableRig, ForceRig, make_rig
from rthmt_mj.rig.package import load_package, package_of, shipped
from rthmt_mj.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1]
SC = ROOT / "rthmt_mj" / "scenarios"
FB = ROOT / "rthmt_mj" / "rigs" / "concepts" / "common" / "FB_ForceLoop.st"


def scenario(name, package, *sets):
    return load_scenario(SC / name, [f'rig.package="rigs/{package}"', *sets])


@functools.lru_cache(maxsize=None)
def disturbance(package: str, closed: bool = True):
    """One period of the 0.15 m, 2 s motion (after its ramp period), shared by the tests."""
    s = scenario("disturbance_rejection.toml", package, "qualification.motion_periods=1",
                 f"actuation.force_loop={'true' if closed else 'false'}")
    return s, *run_disturbance_rejection(s)


# --- the ST function block, in the compiler ------------------------------------------------
TEST_PROGRAM = """
PROGRAM TestLoop
VAR
    fb : FB_ForceLoop;
    bEnable : BOOL := TRUE;
    bClosed : BOOL := TRUE;
    fSet, fAct, fOut : LREAL;
    bSat : BOOL;
END_VAR
fb(bEnable := bEnable, bClosed := bClosed, fSetpoint := fSet, fActual := fAct,
   fFeedForward := 0.5, fKff := 1.0, fKp := 2.0, fKi := 100.0, fCycle_s := 0.001,
   fOutMin := -10.0, fOutMax := 10.0);
fOut := fb.fOut;
bSat := fb.bSaturated;
END_PROGRAM
"""


@pytest.fixture()
def loop_plc(tmp_path):
    (tmp_path / "TestLoop.st").write_text(TEST_PROGRAM)
    return PLC.from_files([FB, tmp_path / "TestLoop.st"], ["TestLoop"])


def test_force_loop_fb_pi_saturation_and_open_loop(loop_plc):
    p = loop_plc
    p.write("TestLoop.fSet", 3.0)
    p.write("TestLoop.fAct", 2.0)
    p.scan()
    # 3 + 0.5 + 2 * 1 + 100 * 1 * 0.001 (the integral takes this cycle's step)
    assert p.read("TestLoop.fOut") == pytest.approx(5.6)
    p.scan()
    assert p.read("TestLoop.fOut") == pytest.approx(5.7)
    # saturated: the output is clamped and the integral holds (anti-windup)
    p.write("TestLoop.fAct", -10.0)
    for _ in range(5):
        p.scan()
    assert p.read("TestLoop.fOut") == 10.0 and p.read("TestLoop.bSat")
    p.write("TestLoop.fAct", 2.0)
    p.scan()
    assert p.read("TestLoop.fOut") == pytest.approx(5.8)  # two steps of integral, not seven
    # open loop: set point and feed-forward only
    p.write("TestLoop.bClosed", False)
    p.scan()
    assert p.read("TestLoop.fOut") == pytest.approx(3.5)


# --- the packages --------------------------------------------------------------------------
def test_packages_name_their_concept_and_plc():
    force, cable = load_package(shipped("force")), load_package(shipped("cable"))
    assert force.actuation == "force" and cable.actuation == "cable"
    assert force.plc_tasks == ["MAIN", "MooringForce"]
    assert cable.plc_tasks == ["MAIN", "MooringCable"]
    assert {d.model for d in cable.drives} == {"winch", "position"}
    s = scenario("rthmt_regular.toml", "cable")
    assert isinstance(make_rig(s, package_of(s.rig), s.cycle_s), CableRig)
    s = scenario("rthmt_regular.toml", "force")
    assert isinstance(make_rig(s, package_of(s.rig), s.cycle_s), ForceRig)


# the RTHMT scenarios with each concept: tests/test_actuation_scenarios.py


# --- the qualification tests ---------------------------------------------------------------
@pytest.mark.parametrize("package", ["dry", "force", "cable"])
def test_qualification_tests_run(package):
    s = scenario("load_tracking.toml", package, "qualification.frequencies_hz=[1.0]")
    m, _ = run_load_tracking(s)
    assert m["outcome"] == "completed"
    b = m["bode"][0]
    assert 0.7 < b["true_gain"] < 1.4 and abs(b["true_phase_deg"]) < 20
    _, m, _ = disturbance(package)
    assert m["outcome"] == "completed"
    assert m["surge_amplitude_m"] == pytest.approx(0.15, rel=0.02)  # the motion was imposed
    assert 0 < m["true_error_rms_n"] < 3.0


def test_springs_drive_lag_is_the_thesis_3_ms():
    """The position-through-springs row: inside the load tracking test the mooring drive's
    position lags its set point by the thesis' ~3 ms [8.0.1] (default tuning)."""
    s = scenario("load_tracking.toml", "dry", 'drive.tuning="default"',
                 "qualification.frequencies_hz=[0.5]")
    m, _ = run_load_tracking(s)
    assert m["drive_position_lag_ms"] == pytest.approx(3.0, abs=0.5)


@pytest.mark.parametrize("package", ["force", "cable"])
def test_removing_the_force_loop_costs_accuracy(package):
    """With the ST force loop open (actuation.force_loop = false), the disturbance rejection
    error grows several times: the loop does the work."""
    errs = {closed: disturbance(package, closed)[1]["true_error_rms_n"]
            for closed in (True, False)}
    assert errs[False] > 3 * errs[True], errs


def test_cable_never_pushes():
    s, m, data = disturbance("cable")
    assert m["line_min_tension_n"] > 0.0  # taut through the large motion (pretension)
    assert np.all(data["line_left_n"] >= 0) and np.all(data["line_right_n"] >= 0)
    # a slack line: the carriage pushed 5 cm towards the left winch, drives off
    rig = make_rig(s, package_of(s.rig), s.cycle_s)
    d = rig.model.data
    d.qpos[rig.model.q_carriage] -= 0.05
    mujoco.mj_forward(rig.model.model, d)
    rig.cycle({"ctrl_word_left": 0, "winch_left_rate_counts": 0, "winch_right_rate_counts": 0,
               "ctrl_word_right": 0, "target_right_counts": 0})
    left, right = rig.line_tensions_n()
    assert left == 0.0  # slack: no push, MuJoCo's force range lets a line only pull
    assert right > 0.0
