"""Issue 18 on the 2-DOF rig: each actuation concept put onto rigs/2dof (rig.actuation = force,
cable; rthmt_mj/rig/concept_package.py picks st_actuation/force_2dof.toml, cable_2dof.toml for
its PLC) runs scenarios/rthmt_2dof.toml, short and on a coarse mesh (20 elements a line, the
mesh the scenario had before its convergence study): completed, on the concept's rig class,
and the mooring force on the carriage follows the FEM's force on BOTH axes (correlated, gain
near one). A wrong sign gives a correlation near -1, an axis whose actuator is disconnected or
fed the other axis' force a low one (checked by flipping the sign in FB_MooringForce.st and
FB_CablePair.st: both axes fail)."""
from __future__ import annotations

import functools
from pathlib import Path

import numpy as np
import pytest

from rthmt_mj.loop.hybrid import HybridRun
from rthmt_mj.loop.rows import channels_of
from rthmt_mj.rig.concepts import CableRig, ForceRig
from rthmt_mj.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[1]
SC = ROOT / "rthmt_mj" / "scenarios"
SHORT = ["reference.enabled=false", "rthmt.rampstep_cycles=200", "fem.elements_per_line=20",
         "duration_s=3.0", "rthmt.waves_s=0.6"]
RIG = {"force": ForceRig, "cable": CableRig}
AFTER_S = 1.0  # the FEM starts at 0.5 s, its force ramps in over 0.2 s


@functools.lru_cache(maxsize=None)
def run(concept: str):
    s = load_scenario(SC / "rthmt_2dof.toml", [f'rig.actuation="{concept}"', *SHORT])
    hybrid = HybridRun(s)
    result = hybrid.run()
    rows = np.array(result.rows, dtype=float)
    cols = {k: rows[:, j] for j, k in enumerate(channels_of(hybrid.package))}
    return hybrid, result, cols


def smooth(x: np.ndarray, n: int = 50) -> np.ndarray:
    """A 50 ms moving average: the force's content below ~10 Hz."""
    return np.convolve(x, np.ones(n) / n, mode="valid")


@pytest.mark.parametrize("concept", ["force", "cable"])
def test_concept_runs_rthmt_2dof_and_applies_the_fem_force_on_both_axes(concept):
    hybrid, result, c = run(concept)
    assert isinstance(hybrid.rig, RIG[concept])
    assert result.outcome == "completed", result.trip_cause
    w = c["t_s"] > AFTER_S
    for axis in "xy":
        cmd = smooth(c[f"force_command_{axis}_n"][w])
        got = smooth(c[f"force_achieved_{axis}_n"][w])
        assert np.ptp(cmd) > 2.0, axis  # the FEM pulls along this axis: a force to follow
        corr = float(np.corrcoef(cmd, got)[0, 1])
        slope = float(np.polyfit(cmd, got, 1)[0])
        assert corr > 0.8 and 0.75 < slope < 1.25, (axis, corr, slope)
        err = c[f"force_achieved_{axis}_n"][w] - c[f"force_command_{axis}_n"][w]
        rms = np.sqrt(np.mean(c[f"force_command_{axis}_n"][w] ** 2))
        assert np.sqrt(np.mean(err ** 2)) < 0.3 * rms, axis


def test_cable_concept_puts_a_winch_pair_on_each_axis():
    """The cable concept on the 2-DOF rig's MJCF: both mooring drives (left, front) gone, a
    pretensioned winch pair along each axis, each line on its axis' coupled joint, the
    environmental drives kept."""
    import mujoco

    from rthmt_mj.rig.concepts import make_rig
    from rthmt_mj.rig.package import package_of

    s = load_scenario(SC / "rthmt_2dof.toml", ['rig.actuation="cable"', *SHORT])
    pkg = package_of(s.rig)
    assert [d.name for d in pkg.drives] == ["winch_left", "winch_right", "right", "winch_front",
                                            "winch_back", "back"]
    rig = make_rig(s, pkg, s.cycle_s)
    m = rig.model.model
    for gone in ("drive_left", "drive_front"):
        assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, gone) == -1
    for kept in ("drive_right", "drive_back", "carriage"):
        assert mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, kept) >= 0
    for line, joint, coef in (("cable_left", "surge_yoke_slide", 1.0),
                              ("cable_right", "surge_yoke_slide", -1.0),
                              ("cable_front", "carriage_sway", 1.0),
                              ("cable_back", "carriage_sway", -1.0)):
        ten = m.tendon(line).id
        wraps = {m.joint(int(m.wrap_objid[w])).name: float(m.wrap_prm[w])
                 for w in range(m.tendon_adr[ten], m.tendon_adr[ten] + m.tendon_num[ten])}
        assert wraps[joint] == coef, (line, wraps)
    for pair in (0, 1):
        t_l, t_r = rig.line_tensions_n(pair)
        assert t_l > 0 and t_r > 0  # pretensioned
    assert rig.force_on_carriage_n() == pytest.approx([0.0, 0.0], abs=1e-6)  # at rest


def test_a_concept_on_a_2dof_package_with_another_plc_names_the_key(tmp_path):
    """The 2-DOF concept files replace st_2dof's I/O map: a 2-DOF package with another map
    (a lab's edit) is one ConfigError naming the scenario's key; so is an unknown concept."""
    from rthmt_mj.errors import ConfigError

    src = (ROOT / "rthmt_mj" / "rigs" / "2dof" / "rig.toml").read_text()
    io = (ROOT / "rthmt_mj" / "rigs" / "2dof" / "plc" / "rig_io.toml").read_text()
    (tmp_path / "rig_io.toml").write_text(io.replace('"GVL.Ring4" = "ring_4"\n', ""))
    rig = ROOT / "rthmt_mj" / "rigs" / "2dof"
    text = src.replace('model = "model/', f'model = "{rig}/model/').replace(
        'sources = "plc"', f'sources = "{rig}/plc"').replace(
        'io_map = "plc/rig_io.toml"', 'io_map = "rig_io.toml"')
    assert 'io_map = "rig_io.toml"' in text
    (tmp_path / "rig.toml").write_text(text)
    with pytest.raises(ConfigError, match=r"key 'rig.actuation': .*I/O map replaces the 2-DOF"):
        load_scenario(SC / "rthmt_2dof.toml", [f'rig.package="{tmp_path}"',
                                               'rig.actuation="force"'])
    with pytest.raises(ConfigError, match="rig.actuation"):
        load_scenario(SC / "rthmt_2dof.toml", ['rig.actuation="hydraulic"'])


@pytest.mark.parametrize("concept", ["force", "cable"])
def test_a_2dof_concept_package_passes_rig_check(tmp_path, concept):
    """A package of four lines (rigs/2dof with the concept, as rigs/force is rigs/dry's):
    `rig check` finds its MJCF (the winch pairs), PLC (the concept's programs after MAIN) and
    I/O map (every signal the twin produces or consumes) consistent."""
    from rthmt_mj.rig_check import check_package

    (tmp_path / "rig.toml").write_text(
        f'name = "2dof_{concept}"\ndescription = "the 2-DOF rig, {concept}"\n'
        f'base = "{ROOT / "rthmt_mj" / "rigs" / "2dof"}"\nactuation = "{concept}"\n')
    assert check_package(tmp_path) == []
