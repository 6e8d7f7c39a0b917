"""Rig quantities the ST also holds are written into the PLC at start-up and checked (issue 13
item 3): the twin and its PLC cannot disagree without a word."""
import pytest

from rthmt_mj.errors import ConfigError
from rthmt_mj.loop.plc_constants import (check_rig_constants, check_rig_constants_in_plc,
                                         rig_constants_1dof, rig_constants_2dof,
                                         write_rig_constants)
from rthmt_mj.loop.plc_setup import package_plc, rig_plc
from rthmt_mj.rig.package import load_package, shipped
from rthmt_mj.scenario import load_scenario

from conftest import SCENARIOS


def test_a_stiffer_spring_reaches_the_plc_and_its_force_law():
    s = load_scenario(SCENARIOS / "rthmt_regular.toml", ["rig.spring_stiffness_n_per_m=120",
                                                         "drive.software_limit_left_m=0.3"])
    plc = rig_plc()
    write_rig_constants(plc, rig_constants_1dof(s))
    assert plc.read("SurgeForce.springstiff1") == 120.0 == plc.read("SurgeForce.springstiff2")
    assert plc.read("DriveCommandsLeft.MaxlimitLeftDrive") == pytest.approx(3_000_000)
    plc.write_inputs({"diPosActualValue1": 0, "diPosActualValue2": 0, "LM10": 10_000})
    plc.scan()
    plc.scan()
    # surge -0.01 m, drives home: the left spring shortens 1 cm at 120 N/m
    assert plc.read("SurgeForce.Fx1") == pytest.approx(120.0 * (-0.01 + 0.3335), rel=1e-12)


def test_a_plc_holding_other_constants_is_refused_naming_the_key():
    s = load_scenario(SCENARIOS / "rthmt_regular.toml", ["rig.spring_stiffness_n_per_m=120"])
    plc = rig_plc()  # the ST's own 60.9 N/m, as a TwinCAT project never updated
    with pytest.raises(ConfigError, match="rig.spring_stiffness_n_per_m.*SurgeForce.springstiff1"):
        check_rig_constants_in_plc(plc, rig_constants_1dof(s))


def test_the_2dof_plc_gets_the_same_constants():
    s = load_scenario(SCENARIOS / "rthmt_2dof.toml", ["rig.spring_stiffness_n_per_m=80"])
    plc = package_plc(load_package(shipped("2dof")), 0.001)  # the 2-DOF rig's PLC
    write_rig_constants(plc, rig_constants_2dof(s))
    assert plc.read("MAIN.fbSway.k2") == 80.0 and plc.read("MAIN.fbSurge.k1") == 80.0


@pytest.mark.parametrize("override, key", [
    ("drive.software_limit_left_m=0.45", "drive.software_limit_left_m"),
    ("drive.software_limit_right_m=0.42", "drive.software_limit_right_m"),
])
def test_a_software_limit_outside_the_end_switches_is_refused(override, key):
    s = load_scenario(SCENARIOS / "rthmt_regular.toml", [override])
    with pytest.raises(ConfigError, match=key):
        check_rig_constants(s, "rthmt_regular.toml")


def test_a_feed_forward_beyond_the_rigs_friction_is_refused():
    s = load_scenario(SCENARIOS / "rthmt_regular.toml", ["rthmt.friction_compensation=true",
                                                         "rig.friction_kinetic_n=1.0"])
    with pytest.raises(ConfigError, match="rthmt.friction_compensation_n"):
        check_rig_constants(s)


def test_run_refuses_it_before_a_run_folder_exists(tmp_path):
    from rthmt_mj.run import run_file

    with pytest.raises(ConfigError, match="drive.software_limit_left_m"):
        run_file(SCENARIOS / "rthmt_regular.toml", ["drive.software_limit_left_m=0.5"],
                 out_dir=tmp_path / "run")
    assert not (tmp_path / "run").exists()
