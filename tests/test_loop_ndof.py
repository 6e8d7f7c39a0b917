"""One loop for N coupled DOFs (issue 16 item 2): the loop, its channels, the link per DOF and
the numerical reference take N from the package, not from a 1 or a 2 in the code.

A 3-DOF package made from rigs/2dof as a lab would (``rthmt rig new``, then by hand): the
carriage gets a heave slide (gravity compensated, no drive, no spring) coupled to the FEM's
z axis, and the PLC four LREALs for it (what it sends, receives, measures, commands). The
PLC leaves the heave it sends at 0: a passive third DOF. So surge and sway must come out as
the 2-DOF rig's, and the FEM's vertical force must arrive in the PLC's variable.
"""
import dataclasses
import math
import re

import numpy as np
import pytest

from rthmt_mj.fem.system import MooringSystem
from rthmt_mj.procedures.dof_metrics import dof_metrics
from rthmt_mj.loop.hybrid import HybridRun
from rthmt_mj.loop.reference import PointMass, simulate
from rthmt_mj.loop.rows import CHANNELS, dof_channels
from rthmt_mj.rig.new import new_package
from rthmt_mj.rig.package import load_package
from rthmt_mj.scaling import RIG
from rthmt_mj.scenario import load_scenario

from conftest import SCENARIOS

# short, coarse, a short start ramp (the criteria's window is after it) and the waves early
SHORT = ["duration_s=2.0", "fem.elements_per_line=20", "rthmt.rampstep_cycles=300",
         "rthmt.waves_s=0.6"]

HEAVE = '''
[[coupled]]
joint = "carriage_heave"
axis = "z"
stiction = "heave_stiction"
encoder = "heave_counts"
start_scatter = false
to_fem = "MAIN.HeaveFromPLC"
from_fem = "MAIN.ForceZFromFEM"
position = "MAIN.Heave"
command = "MAIN.ForceZ"
'''


def three_dof_rig(tmp_path):
    folder = new_package("rig3", "2dof", cwd=tmp_path)
    xml = next((folder / "model").glob("*.xml"))
    text = xml.read_text()
    text = text.replace('<body name="carriage" pos="0 0 0.03">',
                        '<body name="carriage" pos="0 0 0.03" gravcomp="1">')
    text = re.sub(r'(<joint name="carriage_sway"[^>]*/>)', r'\1\n        <joint name="carriage_heave"'
                  r' class="wagon" axis="0 0 1" range="-0.2 0.2" margin="0.03"/>', text)
    text = text.replace('</actuator>', '  <general name="heave_stiction" joint="carriage_heave" '
                        'gaintype="fixed" gainprm="0" biastype="affine" biasprm="0 0 0"/>\n'
                        '  </actuator>')
    text = text.replace('qpos="0 0 0 0 0 0 0"', 'qpos="0 0 0 0 0 0 0 0"')
    xml.write_text(text)
    toml = folder / "rig.toml"
    text = toml.read_text()
    i = text.index("[trip_causes]")
    toml.write_text(text[:i] + HEAVE.lstrip() + "\n" + text[i:])
    main = folder / "plc" / "MAIN.st"
    st = main.read_text()
    main.write_text(st.replace("    SurgeFromPLC, SwayFromPLC : LREAL;",
                               "    SurgeFromPLC, SwayFromPLC : LREAL;\n"
                               "    HeaveFromPLC, ForceZFromFEM, Heave, ForceZ : LREAL;", 1))
    return folder


def _run(scenario, watch=()):
    hybrid = HybridRun(scenario)
    # Newton factoring on every step's first iteration: the step that reuses the previous
    # factorization (the default) decides when to refactor on the correction's ratio, a
    # threshold round-off can flip, and the 3-DOF rig's extra joint gives MuJoCo other
    # round-off; what this file compares is the loop's DOF wiring, to round-off
    hybrid.fem.integration = dataclasses.replace(hybrid.fem.integration, reuse_factorization=False)
    hybrid.watched = [hybrid.plc.symbol(name).get for name in watch]  # after the channels
    result = hybrid.run()
    data = {k: np.asarray(v) for k, v in zip([*hybrid.channels, *watch], zip(*result.rows))}
    return hybrid, result, data


def test_a_3dof_package_runs_in_the_one_loop_with_its_dofs_channels(tmp_path):
    folder = three_dof_rig(tmp_path)
    assert load_package(folder).dof == 3
    s3 = load_scenario(SCENARIOS / "rthmt_2dof.toml", [f'rig.package="{folder}"', *SHORT])
    assert s3.kind == "rthmt_2dof"  # the per-DOF criteria and report
    h3, r3, d3 = _run(s3, ["MAIN.ForceZFromFEM"])
    assert h3.n_dof == 3 and list(h3.channels) == list(dof_channels(h3.package))
    for key in ("heave_m", "force_command_z_n", "force_achieved_z_n", "fem_force_z_full_n",
                "ring_mooring_z_n", "carriage_z_m"):
        assert key in h3.channels
    assert h3.coupling.axes == (0, 1, 2)
    assert r3.outcome == "completed", r3.trip_cause
    # the FEM's vertical force (the lines hang from the fairleads: downwards, full scale)
    # comes over the link, step by step, into the PLC's variable of the third DOF
    fz, fz_plc = d3["fem_force_z_full_n"], d3["MAIN.ForceZFromFEM"]
    assert fz[-1] < -1e5 and math.isfinite(fz[-1])
    changed = np.flatnonzero(np.diff(fz_plc)) + 1
    assert len(changed) > 100  # a new force every link step ...
    # ... as the link delivers it (the first at startRTHMT: the FEM's static force)
    assert d3["t_s"][changed[0] - 1] == pytest.approx(r3.start_time_s, abs=1e-9)
    assert set(changed[1:]) <= set(np.flatnonzero(d3["link_new"]))
    assert fz_plc[-1] == pytest.approx(fz[-1], rel=1e-3)  # a few ms old
    assert np.all(d3["heave_m"] == 0.0)  # what the PLC measures: it has no heave sensor
    # surge and sway as on the 2-DOF rig: the third DOF is passive (the PLC sends 0 heave)
    s2 = load_scenario(SCENARIOS / "rthmt_2dof.toml", SHORT)
    h2, r2, d2 = _run(s2)
    assert (r3.fem_steps, len(r3.rows)) == (r2.fem_steps, len(r2.rows))
    # (to round-off: MuJoCo's solver has one more joint; mixing two DOFs' symbols or forces
    # would differ by the signals themselves)
    for key in h2.channels:
        scale = max(np.abs(d2[key]).max(), 1e-3)
        assert np.allclose(d3[key], d2[key], rtol=0, atol=1e-9 * scale), key
    # the criteria per DOF: the third has its own keys, surge and sway's are the 2-DOF rig's
    m3, m2 = dof_metrics(s3, r3, d3, h3), dof_metrics(s2, r2, d2, h2)
    for a in "xyz":
        assert math.isfinite(m3[f"J2_{a}_pct"]) and f"command_spring_rms_error_ratio_{a}" in m3
        assert set(m3[f"lag_parts_{a}_ms"]) == {"desired_to_command", "command_to_spring",
                                               "spring_to_ring"}
    assert "heave_rms_m" in m3 and "J2_z_pct" not in m2
    for key in ("J1_x_ms", "J2_x_pct", "J3_x_pct", "J1_y_ms", "J2_y_pct", "J3_y_pct"):
        assert m3[key] == pytest.approx(m2[key], rel=1e-6), key
    # a lag is the peak of a cross-correlation, refined by a parabola: a perturbation eps of
    # the signals (above: 1e-9 of their scale) moves it by ~eps / (2 pi f dt)^2 samples, at
    # the 5 s sine and the 1 ms cycle ~6e-4 ms (rel=1e-6, 5e-6 ms, held with the one-sided
    # window, not with the two-sided one: issue 30)
    wave_hz, cycle_s = 1.0 / s3.rthmt.wave_period_s, s3.cycle_s
    lag_tol_ms = 1e-9 / (2 * math.pi * wave_hz * cycle_s) ** 2 * cycle_s * 1e3
    for part, value in m2["lag_parts_x_ms"].items():
        assert m3["lag_parts_x_ms"][part] == pytest.approx(value, abs=lag_tol_ms), part


def test_the_reference_per_dof_is_the_1dof_reference_along_a_dof_held_still():
    """simulate() for N DOF (the per-axis path) against its 1-DOF path: surge with sway
    coupled but held still (an immovable mass) is the 1-DOF reference."""
    def fem():
        return MooringSystem.from_moordyn(SCENARIOS / "decks" / "asgard_b_16line.txt",
                                          elements_per_line=20)

    n, dt = 3000, 0.001
    env = 2.0 * np.sin(2 * np.pi * np.arange(n) * dt / 1.5)
    one = simulate(fem(), PointMass(40.0, 0.01), 0.01, env, dt, 0.005, RIG)
    env2 = np.column_stack([env, np.zeros(n)])
    two = simulate(fem(), [PointMass(40.0, 0.01), PointMass(1e30, 0.0)], [0.01, 0.0], env2, dt,
                   0.005, RIG, axes=(0, 1))
    assert two.shape == (n, 2) and np.max(np.abs(two[:, 1])) < 1e-20
    assert np.max(np.abs(one)) > 0.005  # it moved
    np.testing.assert_allclose(two[:, 0], one, rtol=0, atol=1e-12)
    # the per-axis path takes each DOF's own axis, not x for the first: sway moving, surge held
    # still, is the one DOF along y
    y_one = simulate(fem(), [PointMass(40.0, 0.01)], [0.01], env, dt, 0.005, RIG, axes=(1,))
    yx = simulate(fem(), [PointMass(40.0, 0.01), PointMass(1e30, 0.0)], [0.01, 0.0], env2, dt,
                  0.005, RIG, axes=(1, 0))
    assert np.max(np.abs(y_one[:, 0] - one)) > 1e-4  # sway is not surge on this mooring
    np.testing.assert_allclose(yx[:, 0], y_one[:, 0], rtol=0, atol=1e-12)


def test_the_loop_takes_n_from_the_package():
    s = load_scenario(SCENARIOS / "rthmt_regular.toml", ["duration_s=0.01"])
    h = HybridRun(s)
    assert s.kind == "rthmt" and h.n_dof == 1 == len(h.coupling.axes) == len(h.sym_from_fem)
    assert h.channels is CHANNELS  # the 1-DOF names (surge_m, force_command_n, ...)
    h.run()
