"""A second lab's rig judged as the lab's (issue 37): tests/packages/gantry, written by hand
(not a copy of a shipped package): a 40 kg raft on an x-y gantry, ONE coil spring and ONE
position servo per axis, 150 N/m on x with the servo on the -x side, 90 N/m on y with the
servo on the +y side, no wave maker, its own MJCF (the bridge carries the raft's y rail and
the y servo), ST (GantryTask, FB_CoilServo, GVL_Gantry), I/O map and link names, at 1:16 on
the shipped 2-line deck (no 3-line deck is shipped).

One decay (a hand's pull on BOTH axes, rthmt.decay_release_dof_m) is run once for the module;
its run, its recording and the design check of the same scenario are judged against what the
package says, with bounds from independent reasons written beside them.
"""
from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from rthmt_mj.rig.package import load_package
from rthmt_mj.rig_check import check_package
from rthmt_mj.shipped import DECKS_DIR

GANTRY = Path(__file__).parent / "packages" / "gantry"
# the package's springs and drives, as written by hand in rig.toml and model/gantry.xml
K_X, K_Y = 150.0, 90.0
SIDE_X, SIDE_Y = -1.0, 1.0
PRE_X, PRE_Y = 0.0, 0.01  # the coils' extension at home (m): the y coil pre-tensioned
WATCHED = ["GantryTask.fbY.nSetCounts", "GVL_Gantry.fWantY_N"]
# the hand's pull per axis (m, rig scale): both axes excited
PULL_X, PULL_Y = 0.05, 0.08


def gantry_scenario(tmp_path: Path, extra: str = "", package: Path = GANTRY,
                    rthmt: str = "") -> Path:
    shutil.copy(DECKS_DIR / "asgard_b_2line.txt", tmp_path / "deck.txt")
    path = tmp_path / "gantry_decay.toml"
    path.write_text(f'kind = "rthmt_2dof"\nduration_s = 6.0\n[rig]\npackage = "{package}"\n'
                    '[fem]\ndeck = "deck.txt"\n[rthmt]\nwaves = "none"\n'
                    f'decay_release_dof_m = [{PULL_X}, {PULL_Y}]\ndecay_pull_s = 1.0\n'
                    f'rampstep_cycles = 100\n{rthmt}' + extra)
    return path


@pytest.fixture(scope="module")
def decay(tmp_path_factory):
    """The decay run once, watching the y servo's function block (--watch on an N-DOF run):
    (scenario path, summary, recorded channels as arrays)."""
    from rthmt_mj.record.timeseries import read_timeseries
    from rthmt_mj.run import run_file

    tmp = tmp_path_factory.mktemp("gantry")
    path = gantry_scenario(tmp)
    run, summary = run_file(path, out_dir=tmp / "runs", report=False, watch=WATCHED)
    data = {k: np.asarray(v) for k, v in read_timeseries(run).to_pydict().items()}
    return path, summary, data


def test_the_gantry_passes_rig_check():
    from rthmt_mj.cli import main

    assert check_package(GANTRY) == []
    assert main(["rig", "check", str(GANTRY)]) == 0
    p = load_package(GANTRY)
    assert [(d.name, d.axis, d.side, d.role) for d in p.drives] == [
        ("xservo", 0, SIDE_X, "mooring"), ("yservo", 1, SIDE_Y, "mooring")]
    assert [(c.axis, c.encoder_type, c.encoder_sign) for c in p.coupled] == [
        (0, "DINT", 1), (1, "DINT", -1)]


def test_the_gantrys_springs_are_its_own_in_the_mujoco_model(tmp_path):
    """MuJoCo's own tendons hold 150 and 90 N/m (not one value for both), and its passive
    force on the floater's joints is each coil's pull towards its servo's side: the x coil
    stretched by the bridge moving +x pulls it back to -x, the y coil compressed by the raft
    moving +y relaxes its 1 cm pre-tension and pushes it back to -y beyond; the bridge's
    travel leaves the y coil's length alone."""
    import mujoco

    from rthmt_mj.rig.concepts import make_rig
    from rthmt_mj.scenario import load_scenario

    s = load_scenario(gantry_scenario(tmp_path))
    rig = make_rig(s, load_package(GANTRY), s.cycle_s)
    mdl = rig.model
    assert [float(mdl.model.tendon_stiffness[t]) for t in mdl.ten_drive] == [K_X, K_Y]
    assert [sp.stiffness_n_per_m for sp in mdl.springs] == [K_X, K_Y]
    assert (s.scale.length, s.scale.force) == (16.0, 16.0)  # the package's 1:16
    # at home: the y coil's pre-tension pulls the raft towards +y (its servo's side)
    assert rig.force_on_carriage_n() == pytest.approx([0.0, K_Y * PRE_Y], abs=1e-9)
    dx, dy = 0.010, 0.012
    home = mdl.spring_lengths_m()
    mdl.set_positions([dx, dy], [0.0, 0.0])
    mujoco.mj_forward(mdl.model, mdl.data)
    passive = mdl.data.qfrc_passive
    assert float(passive[mdl.dof_axis[0]]) == pytest.approx(-K_X * dx, rel=1e-6)
    assert float(passive[mdl.dof_axis[1]]) == pytest.approx(K_Y * (PRE_Y - dy), rel=1e-6)
    lengths = mdl.spring_lengths_m()
    assert lengths[0] - home[0] == pytest.approx(dx, abs=1e-9)  # x coil longer
    assert lengths[1] - home[1] == pytest.approx(-dy, abs=1e-9)  # y coil shorter
    mdl.set_positions([0.1, 0.0], [0.0, 0.0])
    assert mdl.spring_lengths_m()[1] == pytest.approx(home[1], abs=1e-9)


def test_the_constants_of_the_gantrys_st_follow_each_spring(tmp_path):
    """The ST's coil constants are each drive's own spring (spring.<name>.*), not one
    rig.spring_stiffness_n_per_m for both."""
    from rthmt_mj.loop.plc_constants import package_constants
    from rthmt_mj.scenario import load_scenario

    s = load_scenario(gantry_scenario(tmp_path))
    held = {c.symbol: c.value for c in package_constants(load_package(GANTRY), s)}
    assert held["GantryTask.fKx"] == K_X and held["GantryTask.fKy"] == K_Y
    assert held["GantryTask.fPreX"] == PRE_X and held["GantryTask.fPreY"] == PRE_Y
    # 0.3 m of 1 um counts, per drive
    assert held["GantryTask.fLimitX"] == pytest.approx(3e5)
    assert held["GantryTask.fLimitY"] == pytest.approx(3e5)


def _rms(v) -> float:
    return float(np.sqrt(np.mean(np.square(v))))


def _servo_follows(set_point_m, kv, v_max, dt, delay_cycles=1):
    """The servo's position as its tuning says (rthmt keys drive): the set point one PLC
    cycle later (written at the cycle's end), limited to its velocity, through the position
    loop's first-order lag 1 / (1 + s / Kv). Written here from the drive's specification,
    not taken from the twin."""
    sp = np.concatenate([np.zeros(delay_cycles), set_point_m[:len(set_point_m) - delay_cycles]])
    a = 1.0 - math.exp(-kv * dt)
    out = np.empty_like(sp)
    ref = x = 0.0
    for i, target in enumerate(sp):
        ref += min(max(target - ref, -v_max * dt), v_max * dt)
        x += a * (ref - x)
        out[i] = x
    return out


# The servo's model above leaves out its 2 kg wagon, its 3 N friction and the PLC's read and
# write within a cycle: its error against the command may be off from the twin's by a part of
# itself; 1.5 times it holds these. A spring of the wrong stiffness (y at 150 N/m: the force
# 150/90 of the command) misses by 67 %, a wrong sign by 200 %: far beyond either axis' bound
# (x ~26 %, y ~2 %).
LAG_BOUND_FACTOR = 1.5
# a sign error puts the achieved force in anti-phase: J2 near 200 %; with the sign right J2
# is the link's and the servo's lag (tests/test_lab_rig.py)
J2_RIGHT_SIGN_MAX_PCT = 25.0


def test_the_decay_completes_and_each_axis_force_has_the_right_sign_and_lag(decay):
    from rthmt_mj.scenario import load_scenario

    path, summary, t = decay
    assert summary["outcome"] == "completed", summary
    s = load_scenario(path)
    kv, v_max = s.drive.resolved()
    window = t["t_s"] > s.rthmt.run_s + 0.1  # coupled, the hand pulling, then free
    m = summary["metrics"]
    pre = {"xservo": PRE_X, "yservo": PRE_Y}
    for a, name, side, k in (("x", "xservo", SIDE_X, K_X), ("y", "yservo", SIDE_Y, K_Y)):
        cmd = t[f"force_command_{a}_n"][window]
        got = t[f"force_achieved_{a}_n"][window]
        assert np.corrcoef(cmd, got)[0, 1] > 0.9, a
        # the force the servo's specification makes from the PLC's set point on the floater
        # as it moved: its coil pulls towards its side, side * k * (side * (servo - floater)
        # + its pre-elongation)
        servo = _servo_follows(t[f"target_{name}_m"], kv, v_max, s.cycle_s)
        spec = side * k * (side * (servo - t[f"carriage_{a}_m"]) + pre[name])[window]
        spec_error = _rms(cmd - spec) / _rms(cmd)
        error = _rms(cmd - got) / _rms(cmd)
        print(f"{a}: corr {np.corrcoef(cmd, got)[0, 1]:.4f}, force error {error:.4f} of the "
              f"command's RMS, the servo's specification's {spec_error:.4f}")
        assert error <= LAG_BOUND_FACTOR * spec_error, (a, error, spec_error)
        assert m[f"J2_{a}_pct"] < J2_RIGHT_SIGN_MAX_PCT, (a, m)
        assert m[f"J1_{a}_ms"] is not None and m[f"J1_{a}_ms"] >= 0.0
    # The numerical reference (the FEM and a frictionless point mass of what moves on the
    # axis) is pulled by the same hand from the FEM's start: on x the twin differs from it by
    # its friction (1.5 N against the x mooring's ~20 N at the release) and its servo's lag;
    # a reference that missed the pull (from rest at home) would be off by the whole motion,
    # 100 %. (y is friction's: test_j4_y_is_the_friction_the_reference_has_not.)
    assert m["J4_x_pct"] < 50.0, m
    assert summary["rig_package"]["drives"] == [
        {"name": "xservo", "role": "mooring", "axis": "x", "side": -1},
        {"name": "yservo", "role": "mooring", "axis": "y", "side": 1}]


def test_the_decay_excites_both_axes(decay):
    """The hand pulls each axis to its own pull, then lets go: y moves (not only x)."""
    path, summary, t = decay
    release = t["t_s"] > 2.6 + 0.05  # the couple at 0.6 s, 1 s of pull, 1 s held
    for a, pull in (("x", PULL_X), ("y", PULL_Y)):
        x = t[f"carriage_{a}_m"]
        # the grip (200 N/m per kg) holds the pull to well within 10 % against the mooring
        assert np.max(x) == pytest.approx(pull, rel=0.1), a
        # free after the release: moving by more than its encoder's counts (5-10 um) and the
        # static friction's hold (2 N against the y lines' ~10 N/m: it slides once let go)
        assert np.ptp(x[release]) > 0.1 * pull, a
    assert summary["metrics"]["sway_rms_m"] > 0.1 * PULL_Y


def test_the_recording_has_each_springs_tension_and_each_drives_set_point(decay):
    """Per drive its set point, position and its spring's true tension; the tension is the
    MJCF's geometry times the package's own stiffness (x coil: bridge - x servo, y coil:
    y servo - raft, from home), each pulling towards its servo's side."""
    _, _, t = decay
    pre = {"xservo": PRE_X, "yservo": PRE_Y}
    for name in ("xservo", "yservo"):
        for ch in (f"target_{name}_m", f"drive_{name}_m", f"spring_{name}_n"):
            assert ch in t, ch
        # the servo follows its set point: within 10 % of its stroke (lag, velocity limit)
        assert _rms(t[f"target_{name}_m"] - t[f"drive_{name}_m"]) < \
            0.1 * np.max(np.abs(t[f"drive_{name}_m"]))
    # what the PLC's own y block computed, watched, is the recorded set point and command
    assert np.array_equal(t["GantryTask.fbY.nSetCounts"] * 1e-6, t["target_yservo_m"])
    assert np.array_equal(t["GVL_Gantry.fWantY_N"], t["force_command_y_n"])
    tx = K_X * (t["carriage_x_m"] - t["drive_xservo_m"] + pre["xservo"])
    ty = K_Y * (t["drive_yservo_m"] - t["carriage_y_m"] + pre["yservo"])
    # 1 % of the force: the recorder's tensions and positions of one cycle (a 1-2 m/s servo
    # moves ~1 mm within a physics step)
    assert _rms(t["spring_xservo_n"] - tx) < 0.01 * _rms(tx)
    assert _rms(t["spring_yservo_n"] - ty) < 0.01 * _rms(ty)
    assert _rms(t["force_achieved_x_n"] - SIDE_X * tx) < 0.01 * _rms(tx)
    assert _rms(t["force_achieved_y_n"] - SIDE_Y * ty) < 0.01 * _rms(ty)


# The design check's decay is the hand's pull and hold (its prescribed path) through the
# linear K(i w) of the FEM taken at the pull's amplitude on the pull's band; the twin's lines
# are nonlinear (drag, the chain's lift-off) and its force comes in 3-5 ms steps. Its peaks
# may differ from the twin's by such a linearisation's error (a quadratic drag's describing
# function against its peak: ~15 %; K over the band at one amplitude: tens of %): a factor 2
# holds it; the wrong models of issue 37 (2k, the environmental lines, the floater's natural
# frequency as the band) were off by 4-80 times.
DESIGN_FACTOR = 2.0
# the twin's speed over 10 FEM steps (40 ms): the servo's answer to each 3-5 ms step of the
# held force runs it at its velocity limit for a few ms, which the design model has not
# (its own note); 40 ms is still 1/25 of the pull's second
SPEED_WINDOW_S = 0.04


def test_the_design_check_describes_the_gantrys_drives_and_agrees_with_its_run(decay, capsys):
    from rthmt_mj.cli import main
    from rthmt_mj.design.check import design_check
    from rthmt_mj.errors import EXIT_DESIGN_FAILED
    from rthmt_mj.scenario import load_scenario

    path, _, t = decay
    # rthmt design: the sway coil (90 N/m) against the 2 lines' sway (~10 N/m) fails the
    # springs / mooring ratio (1/5..5): the servo does the mooring's work (thesis 8.3)
    assert main(["design", str(path)]) == EXIT_DESIGN_FAILED
    out = capsys.readouterr().out
    assert "mooring drive stroke (surge)" in out and "mooring drive stroke (sway)" in out
    s = load_scenario(path)
    r = design_check(s)
    lines = {ln["quantity"]: ln for ln in r["lines"]}
    assert lines["springs / mooring stiffness (sway)"]["status"] == "fail"
    assert lines["springs / mooring stiffness (surge)"]["status"] != "fail"
    assert not any("environmental" in q for q in lines), list(lines)
    assert "springs 150 N/m" in lines["springs / mooring stiffness (surge)"]["note"]
    assert "springs 90 N/m" in lines["springs / mooring stiffness (sway)"]["note"]
    held = (t["t_s"] > s.rthmt.run_s) & (t["t_s"] < s.rthmt.run_s + s.rthmt.decay_pull_s + 1.0)
    n = int(round(SPEED_WINDOW_S / s.cycle_s))
    for tag, name, a in (("surge", "xservo", "x"), ("sway", "yservo", "y")):
        drive = t[f"drive_{name}_m"]
        twin = {"stroke": float(np.max(np.abs(drive[held]))),
                "peak force": float(np.max(np.abs(t[f"spring_{name}_n"][held]))),
                "peak speed": float(np.max(np.abs((drive[n:] - drive[:-n])[held[n:]]))) /
                SPEED_WINDOW_S}
        # the FEM's force the design's friction line weighs (kinetic friction / its peak)
        design_force = s.rig.friction_kinetic_n / lines[f"friction / mooring force ({tag})"]["value"]
        twin_force = float(np.max(np.abs(t[f"force_command_{a}_n"][held])))
        print(f"{tag} mooring force: design {design_force:.4g}, twin {twin_force:.4g}")
        assert 1 / DESIGN_FACTOR < design_force / twin_force < DESIGN_FACTOR, tag
        lim = lines[f"mooring drive stroke ({tag})"]
        assert lim["key"] == "drive.software_limit_left_m"  # the drive's own software_limit
        for what, twin_value in twin.items():
            design = lines[f"mooring drive {what} ({tag})"]["value"]
            print(f"{tag} {what}: design {design:.4g}, twin {twin_value:.4g}")
            assert 1 / DESIGN_FACTOR < design / twin_value < DESIGN_FACTOR, (tag, what)


def test_limits_are_the_drives_own(tmp_path):
    """A rig without an environmental drive needs no drive.software_limit_right_m: one beyond
    the end switches is refused for the shipped 2-DOF rig (it has such drives), not here;
    the gantry's own limit key still is checked."""
    from rthmt_mj.config import ConfigError
    from rthmt_mj.loop.plc_constants import check_rig_constants
    from rthmt_mj.scenario import load_scenario

    def check(extra, package=GANTRY):  # what a run checks before its run folder exists
        check_rig_constants(load_scenario(gantry_scenario(tmp_path, extra, package)))

    beyond = "[drive]\nsoftware_limit_right_m = 0.9\n"  # rig.end_switch_m 0.42
    check(beyond)
    with pytest.raises(ConfigError, match="software_limit_right_m"):
        check(beyond, package=Path("rigs/2dof"))
    with pytest.raises(ConfigError, match="software_limit_left_m"):
        check("[drive]\nsoftware_limit_left_m = 0.9\n")


def test_rig_check_refuses_a_side_the_mjcf_contradicts(tmp_path):
    """The y servo sits on +y in the MJCF; a rig.toml saying side = -1 would record and judge
    the y force with the wrong sign (issue 37): rig check names the key."""
    pkg = tmp_path / "flipped"
    shutil.copytree(GANTRY, pkg)
    toml = pkg / "rig.toml"
    text = toml.read_text()
    assert text.count("side = 1 ") == 1
    toml.write_text(text.replace("side = 1 ", "side = -1 "))
    problems = check_package(pkg, run=False)
    assert len(problems) == 1 and "key 'drives[1].side'" in problems[0], problems
    assert "pulls the floater towards +y" in problems[0]


def test_a_sign_error_in_the_gantrys_st_is_seen_on_both_axes(tmp_path):
    """The servo's set point with the force's sign flipped in FB_CoilServo: the achieved force
    is the command's opposite on both axes (correlation near -1 where it was > 0.9) until
    the rig trips; a completed run would show it in J2 (near 200 %, tests/test_lab_rig.py)."""
    from rthmt_mj.record.timeseries import read_timeseries
    from rthmt_mj.run import run_file

    pkg = tmp_path / "wrong"
    shutil.copytree(GANTRY, pkg)
    st = pkg / "plc" / "FB_CoilServo.st"
    text = st.read_text()
    assert text.count("fRaft_m + fForce_N / fK") == 1
    st.write_text(text.replace("fRaft_m + fForce_N / fK", "fRaft_m - fForce_N / fK"))
    run, summary = run_file(gantry_scenario(tmp_path, package=pkg), out_dir=tmp_path / "runs",
                            report=False)
    m = summary["metrics"]
    if summary["outcome"] == "completed":
        assert m["J2_x_pct"] > 100.0 and m["J2_y_pct"] > 100.0, m
    t = {k: np.asarray(v) for k, v in read_timeseries(run).to_pydict().items()}
    end = summary["trip_time_s"] if summary.get("trip_time_s") is not None else t["t_s"][-1]
    w = (t["t_s"] > 0.65) & (t["t_s"] < end)  # coupled at 0.6 s, to the trip
    assert w.sum() > 20, (summary["outcome"], end)
    for a in "xy":
        r = np.corrcoef(t[f"force_command_{a}_n"][w], t[f"force_achieved_{a}_n"][w])[0, 1]
        print(a, summary["outcome"], summary.get("trip_cause"), f"corr {r:.3f} over "
              f"{w.sum()} cycles")
        assert r < -0.5, (a, r)


def test_a_scenario_gives_one_drive_its_own_spring_and_limit(tmp_path):
    """[rig.drives.NAME] (or --set rig.drives.NAME.KEY=...) over the package's values: the y
    coil softened to 60 N/m and the y servo's limit to 0.2 m reach MuJoCo, the ST's constants
    (spring.yservo.*, limit.yservo) and the checks, the x drive keeps its own; a name the
    package lacks is refused by key."""
    from rthmt_mj.config import ConfigError
    from rthmt_mj.loop.plc_constants import check_rig_constants, package_constants
    from rthmt_mj.rig.concepts import make_rig
    from rthmt_mj.scenario import load_scenario

    own = "[rig.drives.yservo]\nspring_stiffness_n_per_m = 60.0\nsoftware_limit_m = 0.2\n"
    s = load_scenario(gantry_scenario(tmp_path, own))
    mdl = make_rig(s, load_package(GANTRY), s.cycle_s).model
    assert [float(mdl.model.tendon_stiffness[t]) for t in mdl.ten_drive] == [K_X, 60.0]
    held = {c.symbol: c.value for c in package_constants(load_package(GANTRY), s)}
    assert (held["GantryTask.fKx"], held["GantryTask.fKy"]) == (K_X, 60.0)
    assert held["GantryTask.fLimitX"] == pytest.approx(3e5)  # the package's key: 0.3 m
    assert held["GantryTask.fLimitY"] == pytest.approx(2e5)  # its own 0.2 m of 1 um counts
    s = load_scenario(gantry_scenario(tmp_path), ["rig.drives.xservo.spring_stiffness_n_per_m=100"])
    assert [sp.stiffness_n_per_m for sp in make_rig(s, load_package(GANTRY), s.cycle_s)
            .model.springs] == [100.0, K_Y]
    with pytest.raises(ConfigError, match="rig.drives.yservo.software_limit_m"):
        check_rig_constants(load_scenario(gantry_scenario(
            tmp_path, "[rig.drives.yservo]\nsoftware_limit_m = 0.9\n")))
    with pytest.raises(ConfigError, match="rig.drives.zservo"):
        load_scenario(gantry_scenario(tmp_path, "[rig.drives.zservo]\nsoftware_limit_m = 0.2\n"))
    with pytest.raises(ConfigError, match="rig.drives.yservo.spring_stiffness_n_per_m"):
        load_scenario(gantry_scenario(tmp_path, "[rig.drives.yservo]\nspring_stiffness_n_per_m = -1\n"))


# the gantry's own stroke limits ([[coupled]] stroke_limit_m), x and y different
STROKE_X, STROKE_Y = 0.3, 0.25


def test_each_axis_has_its_own_stroke_limit(tmp_path):
    """The floater's stroke limit per coupled DOF: the package's [[coupled]] stroke_limit_m
    (x 0.3 m, y 0.25 m; not the rig-wide rig.surge_limit_m), a scenario's
    [rig.coupled.NAME] over it, reaching the ST's travel constants, the design check's
    floater stroke lines and rig check; bad values and unknown names refused by key."""
    from rthmt_mj.config import ConfigError
    from rthmt_mj.design.check import design_check
    from rthmt_mj.loop.plc_constants import package_constants
    from rthmt_mj.rig.limits import stroke_limit
    from rthmt_mj.scenario import load_scenario

    pkg = load_package(GANTRY)

    def held(s):
        c = {c.symbol: c.value for c in package_constants(pkg, s)}
        return c["GantryTask.fTravelX"], c["GantryTask.fTravelY"]

    def strokes(s):
        lines = {ln["quantity"]: ln for ln in design_check(s)["lines"]}
        return [(lines[f"floater stroke ({tag})"]["key"], lines[f"floater stroke ({tag})"]["limit"])
                for tag in ("surge", "sway")]

    s = load_scenario(gantry_scenario(tmp_path))
    assert [stroke_limit(s, pkg, j) for j in (0, 1)] == [
        (STROKE_X, "coupled[0].stroke_limit_m"), (STROKE_Y, "coupled[1].stroke_limit_m")]
    assert held(s) == (STROKE_X, STROKE_Y)
    assert strokes(s) == [("coupled[0].stroke_limit_m", "0.3 m (coupled[0].stroke_limit_m)"),
                          ("coupled[1].stroke_limit_m", "0.25 m (coupled[1].stroke_limit_m)")]
    # the scenario's own, by the DOF's name, over the package's; the other axis keeps its own
    s = load_scenario(gantry_scenario(tmp_path, "[rig.coupled.sway]\nstroke_limit_m = 0.2\n"))
    assert held(s) == (STROKE_X, 0.2)
    assert strokes(s)[1] == ("rig.coupled.sway.stroke_limit_m",
                             "0.2 m (rig.coupled.sway.stroke_limit_m)")
    s = load_scenario(gantry_scenario(tmp_path), ["rig.coupled.surge.stroke_limit_m=0.28"])
    assert held(s) == (0.28, STROKE_Y)
    # the rig-wide key is the fallback of a [[coupled]] entry without one
    plain = tmp_path / "plain"
    shutil.copytree(GANTRY, plain)
    toml = plain / "rig.toml"
    text = toml.read_text()
    assert text.count("stroke_limit_m = 0.25 ") == 1
    toml.write_text(text.replace("stroke_limit_m = 0.25 ", "# "))
    s = load_scenario(gantry_scenario(tmp_path, package=plain), ["rig.surge_limit_m=0.22"])
    assert stroke_limit(s, load_package(plain), 1) == (0.22, "rig.surge_limit_m")
    assert stroke_limit(s, load_package(plain), 0) == (STROKE_X, "coupled[0].stroke_limit_m")
    # refused by key: a bad value, an unknown DOF, a limit beyond the end stops (0.33 m)
    with pytest.raises(ConfigError, match=r"rig\.coupled\.sway\.stroke_limit_m"):
        load_scenario(gantry_scenario(tmp_path, "[rig.coupled.sway]\nstroke_limit_m = -0.1\n"))
    with pytest.raises(ConfigError, match=r"rig\.coupled\.heave"):
        load_scenario(gantry_scenario(tmp_path, "[rig.coupled.heave]\nstroke_limit_m = 0.1\n"))
    with pytest.raises(ConfigError, match=r"rig\.coupled\.sway\.typo"):
        load_scenario(gantry_scenario(tmp_path, "[rig.coupled.sway]\ntypo = 0.1\n"))
    far = load_scenario(gantry_scenario(tmp_path, "[rig.coupled.sway]\nstroke_limit_m = 0.4\n"))
    problems = check_package(GANTRY, far, run=False)
    assert len(problems) == 1 and "key 'rig.coupled.sway.stroke_limit_m'" in problems[0], problems
    assert "end stops of 'raft_y'" in problems[0]
    toml.write_text(text.replace("stroke_limit_m = 0.25 ", "stroke_limit_m = 0.34 "))
    problems = check_package(plain, run=False)
    assert len(problems) == 1 and "key 'coupled[1].stroke_limit_m'" in problems[0], problems
    toml.write_text(text.replace("stroke_limit_m = 0.25 ", 'stroke_limit_m = "far" '))
    problems = check_package(plain, run=False)
    assert len(problems) == 1 and "coupled[1].stroke_limit_m" in problems[0], problems


def test_the_st_trips_on_the_axis_own_travel(tmp_path):
    """The y travel set to 5 cm by the scenario: the hand's 8 cm pull on y trips the PLC on y
    (its own code), while x (5 cm pulled, 0.3 m travel) does not; the loop notes no end stop
    (the raft is inside the MJCF's stops on both axes)."""
    from rthmt_mj.run import run_file

    path = gantry_scenario(tmp_path, "[rig.coupled.sway]\nstroke_limit_m = 0.05\n")
    path.write_text(path.read_text().replace("duration_s = 6.0", "duration_s = 2.0"))
    _, summary = run_file(path, out_dir=tmp_path / "runs", report=False)
    assert summary["outcome"] == "tripped", summary
    assert summary["trip_cause"] == "raft beyond its travel on y", summary
    assert summary.get("end_stop_time_s") is None


# The y axis excited by a sine force (no wave maker): [[rthmt.inputs]] on the sway
SINE_N, SINE_HZ, SINE_START_S, SINE_RAMP_S = 10.0, 0.5, 1.0, 1.0
SINE_INPUT = (f'[[rthmt.inputs]]\ndof = "sway"\nkind = "sine"\namplitude_n = {SINE_N}\n'
              f'frequency_hz = {SINE_HZ}\nstart_s = {SINE_START_S}\nramp_s = {SINE_RAMP_S}\n')


@pytest.fixture(scope="module")
def sine_y(tmp_path_factory):
    """12 s of the gantry coupled, the raft pushed along y by a 10 N, 0.5 Hz sine from 1 s
    (ramped up over 1 s), x not excited: (scenario path, summary, channels, reference)."""
    import pyarrow.parquet as pq

    from rthmt_mj.record.timeseries import read_timeseries
    from rthmt_mj.run import run_file

    tmp = tmp_path_factory.mktemp("gantry_sine")
    path = gantry_scenario(tmp)
    text = path.read_text().replace("duration_s = 6.0", "duration_s = 12.0")
    path.write_text(text.replace(f"decay_release_dof_m = [{PULL_X}, {PULL_Y}]\n", "")
                    + SINE_INPUT)
    run, summary = run_file(path, out_dir=tmp / "runs", report=False)
    data = {k: np.asarray(v) for k, v in read_timeseries(run).to_pydict().items()}
    ref = {k: np.asarray(v) for k, v in pq.read_table(run / "reference.parquet").to_pydict().items()}
    return path, summary, data, ref


def _phasor(t, x, f_hz, t0):
    """x's complex amplitude at f_hz from t0 on (least squares with an offset and a drift)."""
    w = t >= t0
    a = np.column_stack([np.sin(2 * np.pi * f_hz * t[w]), np.cos(2 * np.pi * f_hz * t[w]),
                         np.ones(w.sum()), t[w]])
    c = np.linalg.lstsq(a, x[w], rcond=None)[0]
    return complex(c[0], c[1])


def test_a_sine_force_input_excites_the_y_axis_and_is_recorded(sine_y):
    """The input's force is applied to the raft along y, cycle by cycle as the scenario
    says, and recorded per DOF (input_force_y_n; x none); the raft answers at the forcing
    frequency."""
    from rthmt_mj.rig.excitation import dof_input_series
    from rthmt_mj.scenario import load_scenario

    path, summary, t, _ = sine_y
    assert summary["outcome"] == "completed", summary
    s = load_scenario(path)
    # the row of a cycle is stamped at its end: the force it applied is the input at t - dt
    want = dof_input_series(s, load_package(GANTRY), t["t_s"] - s.cycle_s)
    # (to a micronewton: the clock's rounding; one cycle off would be ~30 mN)
    np.testing.assert_allclose(t["input_force_y_n"], want[:, 1], rtol=0, atol=1e-6)
    assert np.max(np.abs(t["input_force_y_n"])) == pytest.approx(SINE_N, rel=1e-3)
    assert not np.any(t["input_force_x_n"])
    y = _phasor(t["t_s"], t["carriage_y_m"], SINE_HZ, SINE_START_S + SINE_RAMP_S + 2.0)
    assert abs(y) > 100 * 5e-6  # a hundred of the y encoder's counts


def test_the_y_response_to_the_sine_matches_the_reference_within_friction(sine_y):
    """The numerical reference (rthmt_mj/loop/reference.py) is driven by the same input force
    and has no friction; the twin's raft slides on y against rig.friction_kinetic_n. In the
    describing-function approximation (the motion a sine, friction a square wave against the
    velocity: its fundamental 4 F / pi, along the velocity) the twin's complex amplitude X and
    the reference's X_ref at the forcing frequency obey Z X + i (4 F / pi) X / |X| = F0 and
    Z X_ref = F0 (Z the floater's and the mooring's dynamic stiffness), so exactly

        |X - X_ref| / |X_ref| = 4 F / (pi F0),

    F between the kinetic friction (sliding) and the static (its largest: the stick model's
    breakaway). Besides friction the twin's mooring force is the loop's (link, servo): it
    misses the desired force by J2_y of it, which moves X by at most J2_y |F_mooring| / F0.
    The bound: 4 F_k / (pi F0) - that <= |X - X_ref| / |X_ref| <= 4 F_s / (pi F0) + that. A
    reference that missed the input (the raft at rest) is off by 100 %, one without its
    mooring (a free mass) by |Z - Z_free| / |Z_free| (the lines' ~9 N of the 10 N here)."""
    from rthmt_mj.scenario import load_scenario

    path, summary, t, ref = sine_y
    s = load_scenario(path)
    t0 = SINE_START_S + SINE_RAMP_S + 2.0  # the ramp's transient 2 s past (the lines damp it)
    x = _phasor(t["t_s"], t["carriage_y_m"], SINE_HZ, t0)
    x_ref = _phasor(ref["t_s"], ref["sway_m"], SINE_HZ, t0)
    force = s.scale.force ** 3  # the FEM's force full scale: the force scale cubed
    mooring = abs(_phasor(t["t_s"], t["fem_force_y_full_n"] / force, SINE_HZ, t0))
    loop = summary["metrics"]["J2_y_pct"] / 100.0 * mooring / SINE_N
    low = 4 * s.rig.friction_kinetic_n / (math.pi * SINE_N) - loop
    high = 4 * max(s.rig.friction_static_n, s.rig.friction_kinetic_n) / (math.pi * SINE_N) + loop
    rel = abs(x - x_ref) / abs(x_ref)
    print(f"y at {SINE_HZ} Hz: twin {abs(x) * 1e3:.2f} mm, reference {abs(x_ref) * 1e3:.2f} mm, "
          f"|X - X_ref| / |X_ref| {rel:.4f} in [{low:.4f}, {high:.4f}] (mooring "
          f"{mooring:.3g} N, J2_y {summary['metrics']['J2_y_pct']:.3g} %, J4_y "
          f"{summary['metrics']['J4_y_pct']:.3g} %)")
    assert low <= rel <= high, (rel, low, high)


def test_a_start_up_step_is_timed_after_another(tmp_path):
    """[[start_up]] after = a step's name or "let_go" (the decay's hand letting go), with
    delay_s: due that long after it, in order; refused by key where it names a later or
    unknown step, or gives both at and after."""
    from rthmt_mj.errors import RthmtError
    from rthmt_mj.run import run_file

    pkg = tmp_path / "timed"
    shutil.copytree(GANTRY, pkg)
    toml = pkg / "rig.toml"
    base = toml.read_text()
    steps = ('\n[[start_up]]\nafter = "couple"\ndelay_s = 0.25\nname = "mid-pull"\n'
             'writes = {"GVL_Gantry.bServosOn" = true}\n'
             '\n[[start_up]]\nafter = "let_go"\ndelay_s = 0.3\nname = "after the pull"\n'
             'writes = {"GVL_Gantry.bServosOn" = true}\n')
    toml.write_text(base.replace("\n[[constants]]", steps + "\n[[constants]]", 1))
    path = gantry_scenario(tmp_path, package=pkg)
    path.write_text(path.read_text().replace("duration_s = 6.0", "duration_s = 3.2"))
    _, summary = run_file(path, out_dir=tmp_path / "runs", report=False)
    log = {line.split(" s ", 1)[1]: float(line.split(" s ", 1)[0])
           for line in summary["metrics"]["start_up"]}
    assert log["mid-pull"] == pytest.approx(log["couple"] + 0.25, abs=1.5e-3)
    # the hand lets go after its pull (decay_pull_s) and 1 s held
    assert log["after the pull"] == pytest.approx(log["couple"] + 1.0 + 1.0 + 0.3, abs=1.5e-3)
    for bad, key in (('after = "nothing"', "start_up[3].after"),
                     ('after = "after the pull"', "start_up[3].after"),
                     ('at = 1.0\nafter = "couple"', "start_up[3].at"),
                     ('after = "couple"\ndelay_s = -1.0', "start_up[3].delay_s")):
        toml.write_text(base.replace("\n[[constants]]", f'\n[[start_up]]\n{bad}\nname = "x"\n'
                                     + steps.replace('after = "let_go"', 'after = "x"', 1)
                                     + "\n[[constants]]", 1))
        with pytest.raises(RthmtError, match=key.replace("[", r"\[").replace("]", r"\]")):
            load_package(pkg)


@pytest.fixture(scope="module")
def frictionless_decay(tmp_path_factory):
    """The module's decay with the raft's friction taken off (rig.friction_kinetic_n and
    _static_n 0): (summary, reference series)."""
    import pyarrow.parquet as pq

    from rthmt_mj.run import run_file
    from rthmt_mj.scenario import load_scenario

    tmp = tmp_path_factory.mktemp("gantry_frictionless")
    path = gantry_scenario(tmp)
    path.write_text(path.read_text().replace(
        "[rig]\npackage", "[rig]\nfriction_kinetic_n = 0.0\nfriction_static_n = 0.0\npackage", 1))
    s = load_scenario(path)
    assert (s.rig.friction_kinetic_n, s.rig.friction_static_n) == (0.0, 0.0)
    run, summary = run_file(path, out_dir=tmp / "runs", report=False)
    ref = {k: np.asarray(v) for k, v in pq.read_table(run / "reference.parquet").to_pydict().items()}
    return summary, ref


def test_j4_y_is_the_friction_the_reference_has_not(decay, frictionless_decay):
    """J4_y of the decay measures the raft's friction on y, which the numerical reference has
    not (rthmt_mj/loop/reference.py: no friction, by design): the y lines pull the raft back
    with at most a few N, against 2 N of static friction, so the raft sticks for much of the
    decay where the reference creeps on.

    Without friction the same decay is the loop's alone, and there a derived bound holds: the
    twin's floater moves under the achieved force where the reference's moves under the
    desired one, which it misses by J2 (RMS, of the desired's RMS). Away from resonance
    (|Z| >= m w^2) that error moves the floater by at most J2 of its motion; at resonance the
    lines' damping bounds the gain by 1 / (2 zeta), zeta the reference's own decay's damping
    ratio (criteria.damping_ratio; 1.0: no overshoot, the y decay creeps). So J4 <=
    J2 max(1, 1 / (2 zeta_ref)) per axis. With friction J4_y is far beyond that: the limit of
    a frictionless reference on a friction-dominated axis, not the loop's error."""
    from rthmt_mj.procedures.criteria import damping_ratio

    path, summary, t = decay
    free, ref = frictionless_decay
    assert free["outcome"] == "completed", free
    fm, m = free["metrics"], summary["metrics"]
    release = ref["t_s"] >= 2.6  # the couple at 0.6 s, 1 s of pull, 1 s held
    for a, name in (("x", "surge_m"), ("y", "sway_m")):
        zeta = damping_ratio(ref["t_s"][release], ref[name][release], 0.0)
        bound = fm[f"J2_{a}_pct"] * max(1.0, 1.0 / (2.0 * zeta))
        print(f"{a}: frictionless J4 {fm[f'J4_{a}_pct']:.3g} % <= {bound:.3g} % (J2 "
              f"{fm[f'J2_{a}_pct']:.3g} %, zeta_ref {zeta:.3g}); with friction J4 "
              f"{m[f'J4_{a}_pct']:.3g} %")
        assert fm[f"J4_{a}_pct"] <= bound, (a, fm, zeta)
    # with the raft's friction: J4_y beyond the loop's bound, the raft stuck on y for much
    # of the decay (its speed under the stick threshold) while the frictionless one moves
    zeta_y = damping_ratio(ref["t_s"][release], ref["sway_m"][release], 0.0)
    assert m["J4_y_pct"] > 5 * m["J2_y_pct"] * max(1.0, 1.0 / (2.0 * zeta_y)), m
    def stuck(t_s, y_m):  # the share of the decay under the stick speed (rig.stick_velocity_m_per_s)
        after = t_s > 2.6
        return float(np.mean(np.abs(np.gradient(y_m, t_s)[after]) < 1e-3))

    twin, reference = stuck(t["t_s"], t["carriage_y_m"]), stuck(ref["t_s"], ref["sway_m"])
    print(f"y stuck {twin:.0%} of the decay after the release, the reference {reference:.0%}")
    # the reference stands still only about its turnarounds; a stick of the raft adds at
    # least a fifth of the 3.4 s [choice: 0.7 s of sticking, beyond any turnaround's instant]
    assert twin > reference + 0.2, (twin, reference)


def test_force_inputs_of_each_kind_and_bad_ones_refused(tmp_path):
    """A step and a file input as the scenario says them (a file against the scenario's
    folder, linearly interpolated, zero outside its times); an input on a DOF the package
    lacks, before the floater is coupled, of a 1-DOF rig or with a broken file is refused
    naming the key (the file's line)."""
    from rthmt_mj.config import ConfigError
    from rthmt_mj.rig.excitation import dof_input_series
    from rthmt_mj.scenario import load_scenario

    (tmp_path / "push.csv").write_text("t_s, force_n\n0.0, 0.0\n1.0, 4.0\n2.0, -2.0\n")
    inputs = ('[[rthmt.inputs]]\ndof = "surge"\nkind = "step"\namplitude_n = 3.0\n'
              'start_s = 1.0\nend_s = 2.0\n'
              '[[rthmt.inputs]]\ndof = "sway"\nkind = "file"\nfile = "push.csv"\nstart_s = 1.0\n'
              '[[rthmt.inputs]]\ndof = "sway"\nkind = "step"\namplitude_n = 0.5\nstart_s = 2.5\n')
    s = load_scenario(gantry_scenario(tmp_path, rthmt=inputs))
    f = dof_input_series(s, load_package(GANTRY), np.array([0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5]))
    assert f[:, 0].tolist() == [0.0, 3.0, 3.0, 0.0, 0.0, 0.0, 0.0]
    assert f[:, 1].tolist() == [0.0, 0.0, 2.0, 4.0, 1.0 + 0.5, -2.0 + 0.5, 0.5]

    def refused(text, match, files=None):
        for name, body in (files or {}).items():
            (tmp_path / name).write_text(body)
        with pytest.raises(ConfigError, match=match):
            load_scenario(gantry_scenario(tmp_path, rthmt=text))

    one = '[[rthmt.inputs]]\ndof = "sway"\nkind = "sine"\namplitude_n = 1.0\nstart_s = 1.0\n'
    refused(one.replace('"sway"', '"heave"'), r"rthmt\.inputs\[0\]\.dof")
    refused(one.replace("start_s = 1.0", "start_s = 0.2"), r"rthmt\.inputs\[0\]\.start_s")
    refused(one + "end_s = 0.5\n", r"rthmt\.inputs\[0\]\.end_s")
    refused(one.replace('"sine"', '"wave"'), r"rthmt\.inputs\[0\]\.kind")
    refused(one.replace("amplitude_n = 1.0", "amplitude_n = 1e7"), r"rthmt\.inputs\[0\]\.amplitude_n")
    refused(one + "frequency_hz = 900.0\n", r"rthmt\.inputs\[0\]\.frequency_hz")
    refused(one.replace('"sine"', '"file"'), r"rthmt\.inputs\[0\]\.file")
    refused(one.replace('"sine"', '"file"') + 'file = "bad.csv"\n', r"bad\.csv.*line 3",
            {"bad.csv": "t_s, force_n\n0.0, 1.0\n0.5, lots\n"})
    refused(one.replace('"sine"', '"file"') + 'file = "back.csv"\n', r"back\.csv.*line 3.*rise",
            {"back.csv": "t_s, force_n\n0.0, 1.0\n0.0, 2.0\n"})
    refused(one.replace('"sine"', '"file"') + 'file = "none.csv"\n', r"none\.csv.*not found")
    sled = gantry_scenario(tmp_path, rthmt=one.replace('"sway"', '"surge"'),
                           package=Path(__file__).parent / "packages" / "sled")
    sled.write_text(sled.read_text().replace('kind = "rthmt_2dof"', 'kind = "rthmt"'))
    with pytest.raises(ConfigError, match=r"rthmt\.inputs\[0\].*2 or more coupled DOFs"):
        load_scenario(sled)  # the 1-DOF sled: its recording has no input channel


def test_the_design_check_sees_the_force_input(sine_y):
    """The design check's linear response takes the input's force on the floater (a sine's
    describing function for friction): its sway strokes against the twin's, within the
    design's linearisation factor (DESIGN_FACTOR above); x, not pushed, has no stroke."""
    from rthmt_mj.design.check import design_check
    from rthmt_mj.scenario import load_scenario

    path, _, t, _ = sine_y
    lines = {ln["quantity"]: ln for ln in design_check(load_scenario(path))["lines"]}
    assert "floater stroke (surge)" not in lines
    on = t["t_s"] > SINE_START_S
    for what, twin in (("floater stroke (sway)", t["carriage_y_m"]),
                       ("mooring drive stroke (sway)", t["drive_yservo_m"])):
        design, got = lines[what]["value"], float(np.max(np.abs(twin[on])))
        print(f"{what}: design {design:.4g} m, twin {got:.4g} m")
        assert 1 / DESIGN_FACTOR < design / got < DESIGN_FACTOR, (what, design, got)
