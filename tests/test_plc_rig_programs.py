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
    d1, d2 = 120_000 * 0.5e-7, -40_000 * 0.5e-7  # actual positions: 20 000 bit/mm [C.6]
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
    plc.write_inputs({"diPosActualValue2": -40_000 + 1_000_000})  # 20 000 bit/mm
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


def test_waves_restart_their_clock_when_turned_on_and_ramp_down_when_turned_off():
    plc = rig_plc()
    plc.write("EnvironmentalForcing.TurnOnWaves", True)
    for _ in range(1250):  # a quarter of the 5 s period
        plc.scan()
    peak = plc.read("GVL.motorpos2")
    assert peak == pytest.approx(3e6, rel=1e-3)
    plc.write("EnvironmentalForcing.TurnOnWaves", False)
    ramp = plc.read("EnvironmentalForcing.RampDownCycles")
    values = [peak]
    for _ in range(ramp + 10):
        plc.scan()
        values.append(plc.read("GVL.motorpos2"))
    steps = [abs(b - a) for a, b in zip(values, values[1:])]
    # no jump (appendix E): the set point moves at most its ramp's step per cycle
    assert max(steps) <= peak / ramp * (1 + 1e-9)
    assert values[ramp // 2] == pytest.approx(peak / 2, rel=1e-3)
    assert values[ramp] == 0.0 and values[-1] == 0.0
    plc.write("EnvironmentalForcing.TurnOnWaves", True)
    plc.scan()
    assert plc.read("EnvironmentalForcing.diTime") == 1


def test_start_ramp_does_not_come_back_after_the_listings_counter_wrap():
    """C.5 reset diTime after 1 000 001 cycles but not teller: the ramp ran again and
    rampfactor climbed from 1 to 2. Run ReadSurgePos past that wrap."""
    plc = PLC.from_files([ST_DIR / "GVL.st", ST_DIR / "ReadSurgePos.st"], ["ReadSurgePos"])
    factors = []
    for k in range(1_000_000 + 3 * 10_000):
        plc.scan()
        if k % 1000 == 999 or 999_990 <= k <= 1_000_020:
            factors.append(plc.read("GVL.rampfactor"))
    assert factors[0] == pytest.approx(1000 / 10_000, rel=2e-3)  # ramping at first
    assert factors[9] == pytest.approx(1.0, abs=1e-12)  # done after rampstep cycles
    assert all(f == 1.0 for f in factors[10:])  # and stays there, past the wrap


def test_a_nan_force_trips_the_rig_in_the_st_and_holds_the_set_point():
    plc = rig_plc()
    plc.write("MAIN.WatchdogCycles", 0)  # no numerical side here to feed the watchdog
    _run_rthmt(plc, -2.0e5, cycles=100)
    assert not plc.read("GVL.bTrip")
    held = plc.read("GVL.motorpos1")
    plc.write("MAIN.DoubleFromJava", float("nan"))
    for _ in range(3):
        plc.scan()
    assert not plc.stopped  # the ST's own guard, not the twin's conversion exception
    assert plc.read("GVL.bTrip") is True and plc.read("GVL.TripCause") == 8
    assert plc.read("GVL.motorpos1") == held
    assert plc.outputs["ctrl_word_left"] == 0 and plc.outputs["ctrl_word_right"] == 0


def test_a_right_drive_trip_switches_the_left_drive_off_in_the_same_cycle():
    plc = rig_plc()
    for prog, n in (("DriveCommandsLeft", 1), ("DriveCommandsRight", 2)):
        for flag in ("On", "Enable", "RstHalt"):
            plc.write(f"{prog}.bDrive2{flag}{n}", True)
    plc.scan()
    assert plc.outputs["ctrl_word_left"] == ON
    plc.write("EnvironmentalForcing.fAmp", 4e6)  # beyond the right drive's 3.5e6
    plc.write("EnvironmentalForcing.TurnOnWaves", True)
    while not plc.read("GVL.bTrip"):
        plc.scan()
        assert plc.cycles < 2000
    assert plc.read("GVL.TripCause") == 2
    assert plc.outputs["ctrl_word_left"] == 0 and plc.outputs["ctrl_word_right"] == 0


def test_pullout_ramps_the_surge_sent_to_the_fem():
    plc = rig_plc()
    plc.write("ReadSurgePos.PULLOUT", True)
    plc.write("ReadSurgePos.pulloutStep", 0.0005)
    for _ in range(100):
        plc.scan()
    assert plc.read("GVL.FromPlc") == pytest.approx(0.05)
    # full scale, one cycle behind (MAIN scales before ReadSurgePos runs)
    assert plc.read("MAIN.LRealFromPLC") == pytest.approx(0.0495 * 30)


def test_the_rig_program_set_runs_a_long_rthmt_stretch_correctly():
    """2 000 scans of RTHMT against a closed-form rig state: the set point stays at the
    force law's value every cycle (a scan that skipped a program or lost state would not);
    the speed itself is measured by `rthmt bench plc`."""
    plc = rig_plc()
    force_full = -2.0e5
    _run_rthmt(plc, force_full, cycles=1)
    k, s = 60.9, -0.005
    d1, d2 = 120_000 * 0.5e-7, -40_000 * 0.5e-7
    base = (k * (d2 - s + 0.355)) - k * (s - d1 + 0.312)
    for n in range(2, 2002):
        plc.scan()
        ramp = min(1.0, (n + 1) / 10_000)
        assert plc.read("GVL.rampfactor") == pytest.approx(ramp, rel=1e-12)
        expected = (d1 + ramp * (force_full / 34 ** 3 - base) / 95.8) * 1e7
        assert plc.read("GVL.motorpos1") == pytest.approx(expected, rel=1e-9)
    assert plc.cycles == 2001 and not plc.stopped


def _code(path):
    """The ST without comments and string literals."""
    import re
    text = re.sub(r"\(\*.*?\*\)", " ", path.read_text(), flags=re.S)
    return re.sub(r"//[^\n]*", " ", text)


@pytest.mark.parametrize("folder", ["dry", "2dof"])
def test_rig_st_is_twincat_clean_no_foreign_local_writes_and_qualified_globals(folder):
    """TwinCAT refuses writes to another program's locals, and under
    {attribute 'qualified_only'} every global must be written GVL.x (issue 15 item 1)."""
    import re
    st_dir = ST_DIR.parents[1] / folder / "plc"
    gvl = _code(st_dir / "GVL.st")
    assert "{attribute 'qualified_only'}" in (st_dir / "GVL.st").read_text()
    decl = gvl[gvl.index("VAR_GLOBAL") + len("VAR_GLOBAL"):gvl.index("END_VAR")]
    names = set()
    for line in decl.split(";"):
        if ":" in line:
            names |= {n.strip().split()[0] for n in line.split(":")[0].split(",") if n.strip()}
    programs = {p.stem for p in st_dir.glob("*.st")} - {"GVL"}
    for path in sorted(st_dir.glob("*.st")):
        if path.stem == "GVL":
            continue
        code = _code(path)
        for owner, _ in re.findall(r"\b(\w+)\.(\w+)\s*:=", code):
            assert owner == "GVL" or owner not in programs, f"{path.name} writes {owner}.{_}"
        for name in names:
            bare = re.findall(r"(?<![\w.])%s\b" % re.escape(name), code, flags=re.I)
            assert not bare, f"{path.name} uses {name} unqualified"
