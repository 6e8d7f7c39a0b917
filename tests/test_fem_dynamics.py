"""FEM dynamics against MoorDyn, line breakage, and the CLI's JSON."""
import json
import subprocess
import sys

import numpy as np
import pytest

from rthmt_mj.fem import moordyn_ref
from rthmt_mj.fem.analysis import dynamic, prescribed_motion
from rthmt_mj.fem.system import MooringSystem
from rthmt_mj.fem.variants import write_variant
from tests.fem_helpers import ROOT, TWO_LINE

RANGE_TOL = 0.05  # issue: dynamic tension range within 5 % of MoorDyn's


def test_dynamic_tension_range_matches_moordyn(tmp_path):
    amplitude, period, ramp, duration = 10.0, 20.0, 20.0, 60.0
    ours = dynamic(str(TWO_LINE), "x", amplitude, period, ramp, duration, dt_s=0.05)
    ms = MooringSystem.from_moordyn(TWO_LINE)
    # MoorDyn on the same mesh with a small dtM (0.5 ms)
    deck = write_variant(TWO_LINE, tmp_path / "deck.txt", dtm_s=0.0005)
    ref = moordyn_ref.run({"deck": str(deck), "x0": ms.coupled_x0.tolist(), "dt_s": 0.05,
                           "duration_s": duration, "axis": "x", "amplitude_m": amplitude,
                           "period_s": period, "ramp_s": ramp,
                           "fairlead_lines": [[0, 0], [1, 1]]})
    for k in range(2):
        ours_range = ours["fairlead_tension_max_N"][k] - ours["fairlead_tension_min_N"][k]
        ref_range = ref["fairlead_tension_max_N"][k] - ref["fairlead_tension_min_N"][k]
        assert ours_range == pytest.approx(ref_range, rel=RANGE_TOL)
    span = ref["force_x_max_N"] - ref["force_x_min_N"]
    assert ours["force_x_max_N"] - ours["force_x_min_N"] == pytest.approx(span, rel=RANGE_TOL)


def test_prescribed_motion_ramps():
    assert prescribed_motion(0.0, 2.0, 10.0, 10.0) == (0.0, 0.0)
    x, v = prescribed_motion(12.5, 2.0, 10.0, 10.0)
    assert x == pytest.approx(2.0)
    assert v == pytest.approx(0.0, abs=1e-12)


def test_broken_line_force_drops_to_zero_and_the_rest_stays_finite():
    ms = MooringSystem.from_moordyn(TWO_LINE)
    ms.initialize()
    x = ms.coupled_x0.copy()
    v = np.zeros_like(x)
    ms.break_line(0, at_time_s=2.0)
    dt = 0.05
    for i in range(200):
        f = ms.step(x, v, i * dt, dt).reshape(-1, 3)
        if i * dt + dt < 2.0:
            assert np.linalg.norm(f[0]) > 1e6
    assert np.linalg.norm(f[0]) == 0.0
    assert ms.fairlead_tensions()[0] == 0.0
    assert np.isfinite(ms.X).all()
    assert np.linalg.norm(f[1]) > 1e6  # the other line still holds
    # the broken line falls towards the seabed
    assert ms.node_positions(0)[:-1, 2].max() < -20.0 - 10.0  # the fairlead node stays put


def test_coupled_force_is_the_fairlead_tension():
    ms = MooringSystem.from_moordyn(TWO_LINE)
    f = ms.initialize().reshape(-1, 3)
    np.testing.assert_allclose(np.linalg.norm(f, axis=1), ms.fairlead_tensions())


def _cli(*args):
    proc = subprocess.run([sys.executable, "-m", "rthmt_mj.cli", "fem", *args],
                          capture_output=True, text=True, cwd=ROOT)
    return proc.returncode, proc.stdout, proc.stderr


def test_cli_statics_and_restoring_json():
    code, out, err = _cli("statics", str(TWO_LINE), "--json")
    assert code == 0, err
    data = json.loads(out)
    assert len(data["fairlead_tension_N"]) == 2 == len(data["anchor_tension_N"])
    # about 2270 kN pretension (docs/reference/rig-facts.md)
    assert data["fairlead_tension_N"][0] == pytest.approx(2.27e6, rel=0.01)
    code, out, err = _cli("restoring", str(TWO_LINE), "--axis", "x", "--offsets=-40:40:10",
                          "--json")
    assert code == 0, err
    data = json.loads(out)
    assert data["offsets_m"] == [-40, -30, -20, -10, 0, 10, 20, 30, 40]
    fx = [f[0] for f in data["force_N"]]
    assert all(b < a for a, b in zip(fx, fx[1:]))  # restoring: force falls with offset


def test_cli_dynamic_json():
    code, out, err = _cli("dynamic", str(TWO_LINE), "--axis", "x", "--amplitude", "5",
                          "--period", "20", "--ramp", "20", "--duration", "60", "--json")
    assert code == 0, err
    data = json.loads(out)
    assert set(data) == {"fairlead_tension_max_N", "fairlead_tension_min_N", "force_x_max_N",
                         "force_x_min_N"}
    assert data["force_x_max_N"] > 0 > data["force_x_min_N"]
