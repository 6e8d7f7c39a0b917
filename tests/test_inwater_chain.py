"""The hull's motion chain (issue 32): the IMU model (rthmt_mj/rig/imu.py), the fusion of the
optical tracker and the IMU in the compiled ST (rigs/hull/plc: ReadMotion, FB_SurgeFusion)
against the tracker's filter (FB_PoseFilter), and the mechanism study's own measures
(studies/inwater_mechanism.py)."""
from __future__ import annotations

import math
import re

import numpy as np
import pytest

from rthmt_mj.plc.runtime import PLC
from rthmt_mj.rig.fusion import FusionConfig, frame_latency_s, fusion_settings
from rthmt_mj.rig.imu import G_M_PER_S2, Imu, ImuConfig, specific_force_x
from rthmt_mj.rig.optical import TrackingConfig
from rthmt_mj.shipped import PACKAGE_DIR
from studies.inwater_chain import tracker_filter_writes

CYCLE_S = 0.001
HULL_PLC = PACKAGE_DIR / "rigs" / "hull" / "plc"
DRY_PLC = PACKAGE_DIR / "rigs" / "dry" / "plc"
WATCHDOG_S = 5.0  # unpaced scans on a shared machine


def _ry(theta):
    c, s = math.cos(theta), math.sin(theta)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def test_accelerometer_reads_gravity_through_the_pitch_and_the_surge_acceleration():
    # at rest pitched bow down by theta: the body's x axis points below the horizon, the
    # specific force (a - g) . e_x = -g sin(theta)
    th = 0.01
    assert specific_force_x(np.zeros(3), _ry(th)) == pytest.approx(-G_M_PER_S2 * math.sin(th))
    assert specific_force_x(np.array([0.3, 0, 0]), np.eye(3)) == pytest.approx(0.3)


def test_imu_noise_bias_rate_and_latency_are_the_configured():
    cfg = ImuConfig(rate_hz=500.0, latency_s=0.0025, accel_noise_density=1e-3,
                    accel_bias_m_per_s2=0.01, gyro_noise_density=2e-4, gyro_bias_rad_per_s=3e-4)
    imu = Imu(cfg, CYCLE_S, np.random.default_rng(3))
    taken, arrived = [], []
    for k in range(20000):
        t = k * CYCLE_S
        if imu.due(t):
            taken.append((t, imu.sample(t, np.zeros(3), np.eye(3), 0.0)))
        s = imu.cycle(t)
        if s is not None and (not arrived or arrived[-1][1] is not s):
            arrived.append((t, s))
    n = len(taken)
    assert n == 10000  # 500 Hz for 20 s
    acc = np.array([s.accel_x_m_per_s2 for _, s in taken])
    gyro = np.array([s.gyro_y_rad_per_s for _, s in taken])
    sigma_a = 1e-3 * math.sqrt(250.0)  # density sqrt(Nyquist band)
    sigma_g = 2e-4 * math.sqrt(250.0)
    # the mean within 5 standard errors, the spread within 5 % (10 000 samples: 0.7 % s.e.)
    assert abs(acc.mean() - 0.01) < 5 * sigma_a / math.sqrt(n)
    assert abs(gyro.mean() - 3e-4) < 5 * sigma_g / math.sqrt(n)
    assert acc.std() == pytest.approx(sigma_a, rel=0.05)
    assert gyro.std() == pytest.approx(sigma_g, rel=0.05)
    # each sample reaches the PLC at the first cycle at or after its latency: 3 ms here
    first = {id(s): t for t, s in taken}
    lags = {round(t - first[id(s)], 6) for t, s in arrived}
    assert lags == {0.003}


def _fusion_plc(tracking, imu_cfg, fusion):
    p = PLC.from_files([DRY_PLC / "GVL.st", HULL_PLC], ["ReadMotion"], cycle_s=CYCLE_S, watchdog_s=WATCHDOG_S)
    for sym, value in fusion_settings(fusion, tracking, imu_cfg, CYCLE_S).items():
        p.write(sym, value)
    return p


def _filter_plc(tracking):
    p = PLC.from_files([DRY_PLC / "GVL.st", DRY_PLC / "FB_PoseFilter.st",
                        DRY_PLC / "ReadTracking.st"], ["ReadTracking"], cycle_s=CYCLE_S,
                       watchdog_s=WATCHDOG_S)
    for sym, value in tracker_filter_writes(tracking, CYCLE_S).items():
        p.write(sym, value)
    return p


def _run(motion, duration_s, tracking, imu_cfg, fusion=None, frames=None):
    """Both chains on x(t) (surge, m; no pitch): frames at the tracker's rate, noiseless,
    delivered after frame_latency_s rounded up to a cycle; the IMU's specific force from the
    second difference of x. ``frames(n, t, x) -> (x, residual)`` may spoil a frame."""
    from rthmt_mj.rig.imu import process_image

    fusion = FusionConfig() if fusion is None else fusion
    fu, pf = _fusion_plc(tracking, imu_cfg, fusion), _filter_plc(tracking)
    imu = Imu(imu_cfg, CYCLE_S, np.random.default_rng(0))
    latency = math.ceil(frame_latency_s(tracking, CYCLE_S) / CYCLE_S - 1e-9)
    period = int(round(1 / (tracking.frame_rate_hz * CYCLE_S)))
    n = int(round(duration_s / CYCLE_S))
    t = CYCLE_S * np.arange(n)
    x = np.array([motion(v) for v in t])
    h = 1e-4
    acc = np.array([(motion(v + h) - 2 * motion(v) + motion(v - h)) / h ** 2 for v in t])
    out = np.empty((n, 2))
    frame = (0, math.nan, math.nan)
    for k in range(n):
        j = k - latency
        if j >= 0 and j % period == 0:
            num = j // period + 1
            xf, res = (x[j], 0.3) if frames is None else frames(num, t[j], x[j])
            frame = (num, xf * 1e3, res)
        if imu.due(t[k]):
            imu.sample(t[k], (acc[k], 0.0, 0.0), np.eye(3), 0.0)
        im = process_image(imu.cycle(t[k]))
        for p, prog in ((fu, "ReadMotion"), (pf, "ReadTracking")):
            p.write(f"{prog}.nFrame", frame[0])
            p.write(f"{prog}.fX_mm", frame[1])
            p.write(f"{prog}.fResidual_mm", frame[2])
            p.write(f"{prog}.fPitch_deg", 0.0 if frame[0] else math.nan)
        fu.write("ReadMotion.nImuSample", im["imu_sample"])
        fu.write("ReadMotion.fAccX", im["imu_accel_x_m_per_s2"])
        fu.write("ReadMotion.fGyroY", im["imu_gyro_y_rad_per_s"])
        fu.scan()
        pf.scan()
        assert not fu.stopped and not pf.stopped, (fu.fault, pf.fault)
        out[k] = fu.read("ReadMotion.fSurge_m"), pf.read("GVL.SurgePosQTM")
    return t, x, out, fu


def _delay_s(t, x, y, from_s):
    keep = t >= from_s
    v = np.gradient(x, t)[keep]
    a = np.column_stack([np.ones(keep.sum()), -v])
    return float(np.linalg.lstsq(a, y[keep] - x[keep], rcond=None)[0][1])


# a 2 ms bound: the IMU's latency (2 ms + half a cycle) is compensated by the output's lead;
# what is left is the cycle's rounding. FB_PoseFilter's delay is the frame's latency, half a
# frame and 1 / (2 pi 5 Hz): 58 ms (docs/optical-tracking.md), so the test tells them apart
FUSION_DELAY_BOUND_S = 0.002


def test_fusion_has_neither_the_frames_latency_nor_the_filters_lag():
    tracking = TrackingConfig()
    imu_cfg = ImuConfig(accel_noise_density=0.0, accel_bias_m_per_s2=0.0,
                        gyro_noise_density=0.0, gyro_bias_rad_per_s=0.0)
    w = 2 * math.pi * 0.5  # 0.5 Hz, 20 mm: a wave-frequency surge, from rest
    t, x, out, _ = _run(lambda v: 0.02 * (1 - math.cos(w * v)), 6.0, tracking, imu_cfg)
    fused, filtered = out[:, 0], out[:, 1]
    assert abs(_delay_s(t, x, fused, 2.0)) < FUSION_DELAY_BOUND_S
    thesis = _delay_s(t, x, filtered, 2.0)
    assert thesis == pytest.approx(0.058, abs=0.006)  # the tracking chain's documented delay
    # the staircase: the fused surge's error is below the bit of a frame's motion
    step_mm = 1e3 * 0.02 * w / tracking.frame_rate_hz  # surge per frame at the peak speed
    assert 1e3 * np.abs(fused[t >= 2.0] - x[t >= 2.0]).max() < 0.1 * step_mm


def test_fusion_estimates_the_accelerometer_bias_and_holds_on_the_imu_in_a_dropout():
    tracking = TrackingConfig()
    bias = 0.005  # 0.5 mg
    imu_cfg = ImuConfig(accel_noise_density=0.0, accel_bias_m_per_s2=bias,
                        gyro_noise_density=0.0, gyro_bias_rad_per_s=0.0)

    def frames(num, t, xf):  # frames 200 to 210 (0.44 s) lost, frame 150 an outlier
        if 200 <= num <= 210:
            return math.nan, math.nan
        if num == 150:
            return xf + 0.03, 0.3  # 30 mm off with a good residual: the gate's job
        return xf, 0.3

    t, x, out, fu = _run(lambda v: 0.0, 12.0, tracking, imu_cfg, frames=frames)
    # the bias state converges (third-order observer, triple pole at 0.5 Hz: e^(-w t) ~ 1e-10
    # after 8 s); a wrong sign would run away
    assert fu.read("ReadMotion.fbFusion.fBias_m_per_s2") == pytest.approx(bias, rel=0.05)
    assert fu.read("ReadMotion.fbFusion.nRejected") == 1
    assert fu.read("ReadMotion.fbFusion.nLost") == 11
    # after the 30 mm outlier and through the dropout the fused surge stays within 0.5 mm:
    # the bias (0.5 mg) integrated over the 0.44 s gap would give 0.5 mm if uncorrected
    late = t >= 5.0
    assert np.abs(out[late, 0]).max() < 5e-4


IL_NAMES = {"LD", "LDN", "ST", "STN", "S", "R", "ADD", "SUB", "MUL", "DIV", "GT", "GE", "EQ",
            "NE", "LE", "LT", "JMP", "JMPC", "JMPCN", "CAL", "CALC", "CALCN", "RET", "RETC",
            "RETCN", "ANDN", "ORN", "XORN", "N", "C"}


def _code(path):
    text = re.sub(r"\(\*.*?\*\)", " ", path.read_text(), flags=re.S)
    return re.sub(r"//[^\n]*", " ", text)


def test_hull_st_is_twincat_clean():
    """No IL keyword (TwinCAT 3 reserves them) as a name, no writes to another program's
    locals, every file a POU of its own name."""
    files = sorted(HULL_PLC.glob("*.st"))
    assert {p.stem for p in files} == {"FB_SurgeFusion", "ReadMotion"}
    programs = {"ReadTracking", "ReadSurgePos", "MAIN", "SurgeForce"} | {p.stem for p in files}
    for path in files:
        code = _code(path)
        assert re.search(r"\b(PROGRAM|FUNCTION_BLOCK)\s+%s\b" % path.stem, code)
        for block in re.findall(r"\bVAR\w*\b(.*?)\bEND_VAR\b", code, flags=re.S):
            for decl in block.split(";"):
                if ":" in decl:
                    name = decl.split(":")[0].split()[0] if decl.split(":")[0].split() else ""
                    assert name.upper() not in IL_NAMES, f"{path.name}: {name}"
        for owner, var in re.findall(r"\b(\w+)\.(\w+)\s*:=", code):
            assert owner not in programs or owner == path.stem, f"{path.name} writes {owner}.{var}"


def test_mechanism_fit_recovers_a_known_stiffness_and_damping():
    from studies.inwater_mechanism import stiffness_damping

    t = np.linspace(0, 60, 6001)
    x = 0.1 * np.exp(-0.01 * t) * np.cos(0.2 * t)
    v = np.gradient(x, t)
    k, c = stiffness_damping(3.0 - 26.0 * x - 12.0 * v, x, v)
    assert k == pytest.approx(26.0, rel=1e-6) and c == pytest.approx(12.0, rel=1e-6)


def test_drag_off_deck_zeroes_the_lines_drag_and_nothing_else(tmp_path):
    from rthmt_mj.fem.deck import read_deck
    from rthmt_mj.shipped import DECKS_DIR
    from studies.inwater_mechanism import drag_off_deck

    src = DECKS_DIR / "asgard_b_2line.txt"
    a, b = read_deck(src), read_deck(drag_off_deck(src, tmp_path / "d.txt"))
    for name, lt in a.line_types.items():
        lb = b.line_types[name]
        assert (lb.cdn, lb.cdt) == (0.0, 0.0) and lt.cdn > 0
        assert (lb.diameter_m, lb.mass_per_m_kg, lb.ea_n, lb.can, lb.cat) == \
            (lt.diameter_m, lt.mass_per_m_kg, lt.ea_n, lt.can, lt.cat)
    assert len(a.lines) == len(b.lines) and len(a.points) == len(b.points)


# the pull-out moves the hull at 0.04 m/s (0.12 m in 3 s): FB_PoseFilter's 58 ms would put
# the PLC's surge 2.3 mm behind; the fusion's few ms, a tenth of a millimetre
LOOP_SURGE_ERROR_BOUND_M = 5e-4


def test_the_loop_runs_on_the_fused_surge(tmp_path):
    """The hull's RTHMT decay with the package's fused chain (tracking.chain = "fusion":
    rigs/hull runs ReadMotion before MAIN, ReadSurgePos sends GVL.SurgePosFused on): the
    surge the PLC uses follows the hull's true surge without the tracking chain's lag; with
    the thesis' filter (chain "filter") the same ST sends the filtered surge, 58 ms late."""
    from rthmt_mj.record.timeseries import read_timeseries
    from rthmt_mj.run import run_file
    from rthmt_mj.shipped import SCENARIOS_DIR

    errors = {}
    for chain in ("fusion", "filter"):
        run_file(SCENARIOS_DIR / "rthmt_decay_in_water.toml",
                 ["duration_s=4.0", "reference.enabled=false", "rthmt.decay_release_m=0.12",
                  f'tracking.chain="{chain}"'], out_dir=tmp_path / chain, report=False)
        tab = read_timeseries(tmp_path / chain)
        t, plc, true = (tab.column(k).to_numpy() for k in ("t_s", "surge_m", "surge_true_m"))
        pulling = (t > 1.5) & (t < 3.5)
        assert np.ptp(true[pulling]) > 0.05  # the hull moves
        errors[chain] = np.abs(plc[pulling] - true[pulling]).max()
    assert errors["fusion"] < LOOP_SURGE_ERROR_BOUND_M
    # the filter's 58 ms at the pull's 0.04 m/s: 2.3 mm behind (the switch switches)
    assert errors["filter"] > 4 * LOOP_SURGE_ERROR_BOUND_M


def test_fused_chain_needs_the_motion_program(tmp_path):
    """tracking.chain = "fusion" on a package without ReadMotion: a clear error naming the
    key, not the filtered surge sent silently."""
    from rthmt_mj.errors import RthmtError
    from rthmt_mj.run import run_file
    from rthmt_mj.shipped import SCENARIOS_DIR

    with pytest.raises(RthmtError, match="tracking.chain"):
        run_file(SCENARIOS_DIR / "rthmt_decay_in_water.toml",
                 ["duration_s=1.0", "reference.enabled=false", 'tracking.chain="fusion"',
                  'tracking.sensor="tracking"', 'rig.package="rigs/dry"'],
                 out_dir=tmp_path / "run", report=False)
