"""The 2-DOF rig (rigs/2dof: rthmt_mj/rigs/2dof/model/rig_2dof.xml, rthmt_mj/rigs/2dof/plc) in the one loop
(rthmt_mj/loop/hybrid.py, N = 2) and its criteria per DOF (rthmt_mj/procedures/dof_metrics.py)."""
import math

import numpy as np
import pytest

from rthmt_mj.fem.analysis import horizontal_equilibrium
from rthmt_mj.fem.system import MooringSystem
from rthmt_mj.procedures.dof_metrics import dof_metrics, dof_reference
from rthmt_mj.loop.hybrid import HybridRun
from rthmt_mj.rig.params import DriveConfig, RigConfig
from rthmt_mj.rig.package import shipped
from rthmt_mj.rig.rig import Rig
from rthmt_mj.scenario import load_scenario

from conftest import SCENARIOS

DRIVE_ON = 0b1110_0000_0000_0000


def run_2dof(*overrides, reference=False):
    # the rig's mechanics and the criteria at the coarse mesh (fast), 15 kg and the drives'
    # default tuning, where the 2-DOF loop is stable and the bands below were set; the shipped
    # scenario runs the RTHMT tuning, where 15 kg runs away in sway (40 kg there) and a
    # frictionless 40 kg carriage runs away too (2026-12-15): docs/VALIDATION.md, Loop
    s = load_scenario(SCENARIOS / "rthmt_2dof.toml",
                      ["fem.elements_per_line=20", "rig.carriage_mass_kg=15",
                       'drive.tuning="default"', *overrides])
    hybrid = HybridRun(s)
    result = hybrid.run()
    data = {k: np.asarray(v) for k, v in zip(hybrid.channels, zip(*result.rows))}
    m = dof_metrics(s, result, data, hybrid)
    if reference:
        m.update(dof_reference(s, hybrid, result, data)["metrics"])
    return result, data, m


def test_cross_table_keeps_each_spring_pair_on_its_axis():
    """Pulled in sway, the surge springs neither stretch nor tilt: no surge force."""
    rig = Rig(RigConfig(package=str(shipped("2dof")), friction_static_n=0.0,
                        friction_kinetic_n=0.0), DriveConfig())
    cmd = {**{f"ctrl_{i}": DRIVE_ON for i in range(1, 5)}, **{f"target_{i}": 0 for i in range(1, 5)}}
    cmd["target_3"] = int(0.1 / 1e-7)  # sway mooring drive 0.1 m towards +y
    for _ in range(4000):
        rig.cycle(cmd)
    x, y = rig.position_m()
    fx, fy = rig.force_on_carriage_n()
    assert y > 0.01  # the carriage followed in sway (it rings, undamped)
    assert abs(x) < 1e-6 and abs(fx) < 1e-6
    tl, tr, _, _ = rig.spring_tensions_n
    assert tl == pytest.approx(tr, abs=1e-9)


def test_mooring_equilibrium_balances_the_as_built_lines():
    fem = MooringSystem.from_moordyn(SCENARIOS / "decks" / "asgard_b_16line.txt",
                                     elements_per_line=20)
    x0 = fem.coupled_x0.reshape(-1, 3)
    f_nominal = fem.initialize(x0.ravel()).reshape(-1, 3)
    dx, dy = horizontal_equilibrium(fem, tol_n=100.0)
    x = x0.copy()
    x[:, 0] += dx
    x[:, 1] += dy
    f = fem.initialize(x.ravel()).reshape(-1, 3)
    assert abs(f_nominal[:, 0].sum()) > 1e5  # the as-built lines pull the platform off
    assert abs(f[:, 0].sum()) < 100.0 and abs(f[:, 1].sum()) < 100.0


def test_2dof_run_off_axis_completes_with_a_sway_force():
    result, data, m = run_2dof("duration_s=20", reference=True)
    assert m["outcome"] == "completed", m["trip_cause"]
    assert not data["trip"].any()
    ratio = m["fem_force_y_rms_full_n"] / m["fem_force_x_rms_full_n"]
    # tan 30 deg = 0.58 for a mooring alike in x and y; the as-built 16 lines differ a
    # little between x and y (0.50 measured): within 25 % of tan 30 deg, and a model
    # that lost the sway coupling (ratio ~0) or the heading (ratio ~1.7) fails
    assert ratio == pytest.approx(math.tan(math.radians(30)), rel=0.25)
    assert m["sway_rms_m"] > 0.005
    # the mooring drives follow their commands (diagnostic) and the rings the desired force
    assert m["command_spring_rms_error_ratio_x"] < 0.2
    assert m["command_spring_rms_error_ratio_y"] < 0.2
    assert m["J2_x_pct"] < 20.0 and m["J2_y_pct"] < 40.0
    # dry friction holds the carriage off the reference, the more on the less loaded axis
    assert 5.0 < m["J4_x_pct"] < m["J4_y_pct"]


def test_2dof_reference_is_what_the_rig_does_without_friction():
    # 40 kg: with the decks' volume-equivalent diameters (their added mass) a frictionless
    # 15 kg carriage runs away at this mesh; the rail's friction had kept it stable
    m = run_2dof("duration_s=20", "rig.friction_static_n=0", "rig.friction_kinetic_n=0",
                 "rig.carriage_mass_kg=40", reference=True)[2]
    assert m["outcome"] == "completed"
    assert m["J4_x_pct"] < 5.0 and m["J4_y_pct"] < 5.0


def test_2dof_head_on_waves_leave_sway_nearly_unloaded():
    m = run_2dof("duration_s=12", "rthmt.wave_heading_deg=0")[2]
    assert m["outcome"] == "completed"
    assert m["fem_force_y_rms_full_n"] < 0.02 * m["fem_force_x_rms_full_n"]


def test_2dof_set_point_limit_trips_all_four_drives():
    # 8e6 counts of environmental sine: 0.69 m on the surge drive, past its 0.35 m limit
    result, data, m = run_2dof("duration_s=5", "rthmt.wave_amplitude_counts=8e6")
    assert m["outcome"] == "tripped"
    assert "environmental drive set point" in m["trip_cause"]
    assert m["drives_off_time_s"] == pytest.approx(m["trip_time_s"], abs=0.0011)
    assert math.isfinite(data["surge_m"][-1])


@pytest.mark.parametrize("override, key", [
    ('rig.model="hull_in_water.xml"', "rig.model"),
    ('rthmt.waves="series"', "rthmt.waves"),
    ('fem.backend="moordyn"', "fem.backend"),
])
def test_2dof_scenario_refuses_what_it_cannot_run(override, key):
    from rthmt_mj.errors import ConfigError

    with pytest.raises(ConfigError, match=key):
        load_scenario(SCENARIOS / "rthmt_2dof.toml", [override])
