"""FEM statics against the analytic elastic catenary and MoorPy."""
import numpy as np
import pytest

from rthmt_mj.fem.analysis import restoring, statics
from rthmt_mj.fem.catenary import solve_catenary
from rthmt_mj.fem.system import MooringSystem
from tests.fem_helpers import SINGLE_WEIGHT_N_PER_M, SIXTEEN_LINE, TWO_LINE, single_line_deck

ANALYTIC_TOL = 0.005  # issue: within 0.5 % on fairlead tension and touchdown point
MOORPY_TOL = 0.01  # issue: MoorPy's statics and restoring curve within 1 %


def _touchdown(ms, w, depth):
    """Touchdown from the first suspended node: near it the line is a parabola
    z = w (x - x_td)^2 / (2 H)."""
    X = ms.node_positions(0)
    anchor = X[0]
    z = X[:, 2] + depth
    x = np.linalg.norm(X[:, :2] - anchor[:2], axis=1)
    H = ms.anchor_tensions()[0]
    i = np.flatnonzero(z > 0.01)[0]
    return x[i] - np.sqrt(2 * H * z[i] / w)


@pytest.mark.parametrize("elements", [160, 320])
def test_analytic_elastic_catenary_with_seabed(tmp_path, elements):
    # a stiff seabed (kBot 3e8 Pa/m) so that the grounded chain sinks < 0.1 mm
    ms = MooringSystem.from_moordyn(single_line_deck(tmp_path, kbot=3e8),
                                    elements_per_line=elements)
    ms.initialize()
    ref = solve_catenary(1257.0, 280.0, 1340.0, SINGLE_WEIGHT_N_PER_M, 1.7e9)
    assert ms.fairlead_tensions()[0] == pytest.approx(ref.fairlead_tension_n, rel=ANALYTIC_TOL)
    assert _touchdown(ms, SINGLE_WEIGHT_N_PER_M, 300.0) == pytest.approx(ref.touchdown_x_m,
                                                                         rel=ANALYTIC_TOL)


def test_tension_error_falls_with_refinement(tmp_path):
    deck = single_line_deck(tmp_path, kbot=3e8)
    ref = solve_catenary(1257.0, 280.0, 1340.0, SINGLE_WEIGHT_N_PER_M, 1.7e9).fairlead_tension_n
    errors = []
    for n in (10, 20, 40, 80, 160):
        ms = MooringSystem.from_moordyn(deck, elements_per_line=n)
        ms.initialize()
        errors.append(abs(ms.fairlead_tensions()[0] / ref - 1))
    assert all(b < a for a, b in zip(errors, errors[1:])), errors
    assert errors[-1] < 1e-4


def _moorpy(deck):
    import moorpy as mp

    ms = mp.System(file=str(deck))
    ms.initialize()
    # MoorPy's default tolerance (0.05 m) leaves the 16-line deck's free points tens of kN
    # out of balance; 1 mm converges them
    assert ms.solveEquilibrium(tol=0.001, maxIter=2000)
    return ms


def _moorpy_fairlead_tensions(mp_sys):
    """Fairlead tension of each mooring line: end B tension of the deck line ending at a
    coupled point."""
    coupled = {p.number for p in mp_sys.pointList if p.type == -1}
    out = []
    for point in mp_sys.pointList:
        if point.number in coupled:
            for line_no in point.attached:
                line = mp_sys.lineList[line_no - 1]
                out.append(line.TB)
    return np.array(out)


@pytest.mark.parametrize("deck", [TWO_LINE, SIXTEEN_LINE], ids=["2line", "16line"])
def test_statics_match_moorpy(deck):
    ours = np.array(statics(str(deck))["fairlead_tension_N"])
    ref = _moorpy_fairlead_tensions(_moorpy(deck))
    assert len(ours) == len(ref)
    np.testing.assert_allclose(ours, ref, rtol=MOORPY_TOL)


@pytest.mark.parametrize("deck", [TWO_LINE, SIXTEEN_LINE], ids=["2line", "16line"])
def test_restoring_curve_matches_moorpy(deck):
    offsets = [-30.0, -15.0, 0.0, 15.0, 30.0]
    ours = np.array(restoring(str(deck), "x", offsets)["force_N"])
    mp_sys = _moorpy(deck)
    coupled = [p for p in mp_sys.pointList if p.type == -1]
    r0 = [p.r.copy() for p in coupled]
    ref = []
    for off in offsets:
        for p, r in zip(coupled, r0):
            p.setPosition(r + np.array([off, 0.0, 0.0]))
        assert mp_sys.solveEquilibrium(tol=0.001, maxIter=2000)
        ref.append(sum(p.getForces() for p in coupled))
    ref = np.array(ref)
    scale = np.abs(ref[:, 0]).max()
    # horizontal restoring force within 1 % (of the curve's largest value near zero offset)
    np.testing.assert_allclose(ours[:, 0], ref[:, 0], rtol=MOORPY_TOL, atol=MOORPY_TOL * scale * 0.1)
    np.testing.assert_allclose(ours[:, 2], ref[:, 2], rtol=MOORPY_TOL)
