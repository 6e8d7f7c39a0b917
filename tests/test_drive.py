"""Drive model against thesis 8.0.1 / 8.1.1 and the AX5000 control word semantics."""
import pytest

from rthmt_mj.rig.drive import BIT_ENABLE, BIT_ON, BIT_RUN, STATUS_FOLLOWING, STATUS_TORQUE
from rthmt_mj.rig.params import DriveConfig, RigConfig
from rthmt_mj.rig.rig import Commands, Rig
from tests.helpers import run_kind

SINE_LAG_TOL_MS = 1.0  # issue: 3 +- 1 ms
STEP_TOL_MS = 5.0  # issue: 31 +- 5 ms and 50 +- 5 ms
ON = BIT_ON | BIT_ENABLE | BIT_RUN


def test_sine_lag_is_about_3_ms():
    result, _ = run_kind("drive_sine", duration_s=8.0)
    assert result["lag_ms"] == pytest.approx(3.0, abs=SINE_LAG_TOL_MS)


def test_sine_lag_is_constant_along_the_path():
    # thesis 8.0.1: "constant along the path of sine curve": the same lag in each half
    from rthmt_mj.procedures.dry_metrics import lag_ms
    import numpy as np

    _, bench = run_kind("drive_sine", duration_s=10.0)
    cols = list(zip(*bench.rows))
    from rthmt_mj.procedures.dry_bench import CHANNELS
    data = {n: np.asarray(c) for n, c in zip(CHANNELS, cols)}
    half = len(data["t_s"]) // 2
    first = lag_ms(data["target_left_m"][2000:half], data["drive_left_m"][2000:half], 0.001)
    second = lag_ms(data["target_left_m"][half:], data["drive_left_m"][half:], 0.001)
    assert first == pytest.approx(second, abs=0.3)


@pytest.mark.parametrize("tuning, expected_ms", [("default", 31.0), ("rthmt", 50.0)])
def test_step_rise_time(tuning, expected_ms):
    result, _ = run_kind("drive_step", duration_s=1.0, drive={"tuning": tuning})
    assert result["rise_time_90_ms"] == pytest.approx(expected_ms, abs=STEP_TOL_MS)


def _rig():
    return Rig(RigConfig(), DriveConfig())


def test_control_word_turns_torque_on_and_off():
    rig = _rig()
    inp = rig.cycle(Commands(0, 0, 0, 0))
    assert inp.wStatusWord1 & STATUS_TORQUE == 0
    inp = rig.cycle(Commands(ON, 0, ON, 0))
    assert inp.wStatusWord1 & STATUS_FOLLOWING
    assert inp.wStatusWord2 & STATUS_FOLLOWING
    # enable without 'on' leaves torque off
    inp = rig.cycle(Commands(BIT_ENABLE | BIT_RUN, 0, ON, 0))
    assert inp.wStatusWord1 & STATUS_TORQUE == 0
    assert rig.model.data.actuator_force[rig.model.act_left] == 0.0


def test_halt_holds_position_and_ignores_target():
    rig = _rig()
    for _ in range(100):
        rig.cycle(Commands(ON, 0, ON, 0))
    start = rig.model.drive_positions_m()[0]
    for _ in range(300):
        inp = rig.cycle(Commands(BIT_ON | BIT_ENABLE, 500_000, ON, 0))  # bit 13 clear: halt
    assert inp.wStatusWord1 & STATUS_TORQUE
    assert not inp.wStatusWord1 & STATUS_FOLLOWING
    assert rig.model.drive_positions_m()[0] == pytest.approx(start, abs=1e-4)


def test_set_points_count_1e_7_m_and_actual_positions_20_000_bit_per_mm():
    """Set points 1e-7 m per bit [C.2 limits], actual positions 20 000 bit per mm [C.6 l. 16]."""
    rig = _rig()
    for _ in range(400):
        inp = rig.cycle(Commands(ON, 100_000, ON, -50_000))
    assert rig.model.drive_positions_m()[0] == pytest.approx(0.01, abs=5e-6)
    assert rig.model.drive_positions_m()[1] == pytest.approx(-0.005, abs=5e-6)
    assert inp.diPosActualValue1 == pytest.approx(200_000, abs=100)  # 10 mm
    assert inp.diPosActualValue2 == pytest.approx(-100_000, abs=100)


def test_magnetic_end_switch_cuts_torque():
    rig = _rig()
    for _ in range(50):
        rig.cycle(Commands(ON, 0, ON, 0))
    for _ in range(1000):
        inp = rig.cycle(Commands(ON, -4_500_000, ON, 0))  # beyond the 0.42 m switch
    assert inp.wStatusWord1 & STATUS_TORQUE == 0
    assert abs(rig.model.drive_positions_m()[0]) < 0.5
    # power off clears the fault, then it can be switched on again
    rig.cycle(Commands(0, 0, ON, 0))
    inp = rig.cycle(Commands(ON, inp.diPosActualValue1 // 2, ON, 0))  # where it is
    assert inp.wStatusWord1 & STATUS_TORQUE


def test_i2t_limits_a_sustained_overload_to_the_continuous_force():
    from rthmt_mj.rig.drive import Drive

    drive = Drive(DriveConfig(), end_switch_m=1.0)
    assert drive.force_limit_n == 1400.0
    t = 0.0
    while drive.force_limit_n == 1400.0 and t < 10.0:
        drive.begin_cycle(ON, 0, 0.0, 0.0, 1400.0, 0.001)
        t += 0.001
    # the AL3806 holds its peak force about 3 s from cold
    assert t == pytest.approx(3.0, abs=0.3)
    assert drive.force_limit_n == 287.0
