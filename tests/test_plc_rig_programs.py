"""The rig's ST programs (appendix C, corrected) compile, run and do what the rig needs."""
import pytest

from rthmt_mj.plc.iomap import load_iomap
from rthmt_mj.plc.runtime import PLC
from tests.plc_helpers import ST_DIR

ON = (1 << 15) | (1 << 14) | (1 << 13)


def rig_plc() -> PLC:
    return PLC.from_files(sorted(ST_DIR.glob("*.st")), ["MAIN"],
                          iomap=load_iomap(ST_DIR / "rig_io.toml"))


def test_all_programs_compile_and_scan():
    plc = rig_plc()
    for _ in range(10):
        plc.scan()
    assert not plc.stopped and plc.cycles == 10
    names = {p.display for p in plc.project.compiler.pous.values()}
    assert {"MAIN", "DriveCommandsLeft", "DriveCommandsRight", "ReadSurgePos", "SurgeForce",
            "EnvironmentalForcing", "TestRunSine"} <= names


def test_read_surge_pos_through_the_encoder_wrap():
    plc = rig_plc()
    surges = []
    # the carriage moves +x from -3 mm to +3 mm: the encoder counts down through 0
    for counts_um in range(3000, -3001, -500):
        plc.write_inputs({"LM10": counts_um % 2**32})
        plc.scan()
        surges.append(plc.read("GVL.Surgepos"))
    expected = [-c * 1e-6 for c in range(3000, -3001, -500)]
    assert surges == pytest.approx(expected, abs=1e-12)
    assert plc.read("GVL.FromPlc") == pytest.approx(0.003)
    plc.scan()  # MAIN scales FromPlc before ReadSurgePos runs: one cycle later
    assert plc.read("MAIN.LRealFromPLC") == pytest.approx(0.003 * 30)  # scaleDisp


def _run_rthmt(plc, force_full_n, pos1=120_000, pos2=-40_000, surge_um=-5_000, cycles=20000):
    plc.write("MAIN.DoubleFromJava", force_full_n)
    plc.write("GVL.startRHTMT", True)
    plc.write("GVL.runRHTMT", True)
    plc.write_inputs({"wStatusWord1": 8, "wStatusWord2": 8, "diPosActualValue1": pos1,
                      "diPosActualValue2": pos2, "LM10": (-surge_um) % 2**32})
    for _ in range(cycles):
        plc.scan()
    return plc


def test_surge_force_law_gives_the_motor_position_for_a_force():
    plc = rig_plc()
    force_full = -2.0e5  # N, full scale
    _run_rthmt(plc, force_full, cycles=10_010)  # past the 10 000-cycle start ramp
    assert plc.read("GVL.rampfactor") == 1.0
    k1 = k2 = 60.9
    s = -0.005  # surge_um = -5000: the encoder counted +5000
    d1, d2 = 120_000e-7, -40_000e-7
    x1, x2 = s - d1, d2 - s
    f1 = k1 * (x1 + 0.312)
    f2_base = k2 * (x2 + 0.355) - k2 * (d2 - d2)  # the environmental drive at its start
    target = force_full / 34 ** 3
    dx = (target - (f2_base - f1)) / 95.8
    assert plc.read("GVL.motorpos1") == pytest.approx((d1 + dx) * 1e7, rel=1e-9)
    assert plc.outputs["target_left_counts"] == round((d1 + dx) * 1e7)


def test_environmental_force_is_not_cancelled_by_the_mooring_drive():
    plc = rig_plc()
    _run_rthmt(plc, 0.0, cycles=10_010)
    before = plc.read("GVL.motorpos1")
    # the environmental drive moves 5 cm: the mooring set point must not follow it
    plc.write_inputs({"diPosActualValue2": -40_000 + 500_000})
    plc.scan()
    assert plc.read("GVL.motorpos1") == pytest.approx(before, abs=1.0)
    assert plc.read("SurgeForce.SumForce") - plc.read("SurgeForce.SumMooring") == pytest.approx(
        60.9 * 0.05, rel=1e-9)


def test_software_limit_turns_both_drives_off():
    plc = rig_plc()
    plc.write("DriveCommandsLeft.bDrive2On1", True)
    plc.write("DriveCommandsLeft.bDrive2Enable1", True)
    plc.write("DriveCommandsLeft.bDrive2RstHalt1", True)
    plc.write("DriveCommandsRight.bDrive2On2", True)
    plc.write("DriveCommandsRight.bDrive2Enable2", True)
    plc.write("DriveCommandsRight.bDrive2RstHalt2", True)
    plc.scan()
    assert plc.outputs["ctrl_word_left"] == ON and plc.outputs["ctrl_word_right"] == ON
    # a huge mooring force asks the left drive beyond +-4 000 000 bit
    _run_rthmt(plc, -1.0e9, cycles=10_020)
    assert plc.read("GVL.bTrip") is True and plc.read("GVL.TripCause") == 1
    assert plc.outputs["ctrl_word_left"] == 0 and plc.outputs["ctrl_word_right"] == 0


def test_waves_restart_their_clock_when_turned_on():
    plc = rig_plc()
    plc.write("EnvironmentalForcing.TurnOnWaves", True)
    for _ in range(1250):  # a quarter of the 5 s period
        plc.scan()
    assert plc.read("GVL.motorpos2") == pytest.approx(3e6, rel=1e-3)
    plc.write("EnvironmentalForcing.TurnOnWaves", False)
    plc.scan()
    assert plc.read("GVL.motorpos2") == 0.0
    plc.write("EnvironmentalForcing.TurnOnWaves", True)
    plc.scan()
    assert plc.read("EnvironmentalForcing.diTime") == 1


def test_pullout_ramps_the_surge_sent_to_the_fem():
    plc = rig_plc()
    plc.write("ReadSurgePos.PULLOUT", True)
    plc.write("ReadSurgePos.pulloutStep", 0.0005)
    for _ in range(100):
        plc.scan()
    assert plc.read("GVL.FromPlc") == pytest.approx(0.05)
    # full scale, one cycle behind (MAIN scales before ReadSurgePos runs)
    assert plc.read("MAIN.LRealFromPLC") == pytest.approx(0.0495 * 30)


def test_the_rig_program_set_is_fast_enough_to_benchmark():
    # correctness of a long run; the speed itself is measured by `rthmt bench plc`
    plc = rig_plc()
    for _ in range(2000):
        plc.scan()
    assert plc.cycles == 2000
