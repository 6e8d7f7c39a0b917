"""Statics that always converges (issue 14 item 4): a 600 m chain-wire-chain deck with free
connection points, at its own (coarse) mesh, from slack to taut, and with the free points
placed far from equilibrium, against MoorPy's analytic multi-segment catenary."""
import contextlib
import io

import numpy as np
import pytest

from rthmt_mj.fem.deck import read_deck
from rthmt_mj.fem.system import MooringSystem

W_TOP_CHAIN = (140.0 - 1025.0 * np.pi / 4 * 0.1512 ** 2) * 9.80665  # N/m
TOP_ELEMENT_M = 150.0 / 6
DECK = """--------------------- MoorDyn Input File ------------------------------------
600 m chain-wire-chain, free connection points on the straight line (as users place them)
---------------------- LINE TYPES --------------------------------------------
TypeName  Diam    Mass/m   EA       BA/-zeta  EI  Cd    Ca   CdAx  CaAx
(name)    (m)     (kg/m)   (N)      (N-s/-)   (-) (-)   (-)  (-)   (-)
chain     0.1512  140.0    7.0e8    -1.0      0   1.33  1.0  0.64  0.5
wire      0.09    40.0     6.0e8    -1.0      0   1.2   1.0  0.01  0.0
---------------------- POINTS --------------------------------
ID  Attachment  X      Y    Z      Mass  Volume  CdA  Ca
(#) (-)         (m)    (m)  (m)    (kg)  (m^3)   (m2) (-)
1   Fixed       {ax}   0    -150   0     0       0    0
2   Free        {p2}  0
3   Free        {p3}  0
4   Coupled     0      0    -15    0     0       0    0
---------------------- LINES --------------------------------------
ID  LineType  AttachA  AttachB  UnstrLen  NumSegs  Outputs
(#) (name)    (#)      (#)      (m)       (-)      (-)
1   chain     1        2        250       10       -
2   wire      2        3        200       8        -
3   chain     3        4        150       6        -
---------------------- OPTIONS -----------------------------------------
0.001    dtM
150      WtrDpth
------------------------- need this line -------------------------------------
"""


def _deck(tmp_path, ax, p2=None, p3=None):
    """Free points on the straight anchor-fairlead line unless given (x y z, Mass ... )."""
    def on_line(f):
        return (ax * (1 - f), 0.0, -150 + f * 135)
    p2 = p2 or on_line(250 / 600)
    p3 = p3 or on_line(450 / 600)
    fmt = "{:.2f} {:.2f} {:.2f}  0     0       0"
    text = DECK.format(ax=ax, p2=fmt.format(*p2), p3=fmt.format(*p3))
    path = tmp_path / f"cwc_{ax}_{abs(hash((p2, p3)))}.txt"
    path.write_text(text)
    return path


def _moorpy_fairlead(path):
    import moorpy as mp

    with contextlib.redirect_stdout(io.StringIO()):
        s = mp.System(file=str(path))
        s.initialize()
        assert s.solveEquilibrium(tol=0.001, maxIter=2000)
    return float(s.lineList[-1].TB)


def _ours(path):
    ms = MooringSystem(read_deck(path))
    ms.initialize()
    return ms, float(ms.fairlead_tensions()[0])


@pytest.mark.parametrize("anchor_x", [-350.0, -450.0, -520.0, -560.0, -575.0, -580.0])
def test_converges_at_the_decks_own_mesh_from_slack_to_taut(tmp_path, anchor_x):
    path = _deck(tmp_path, anchor_x)
    ms, ours = _ours(path)
    assert ms.statics_residual_n < 1.0
    ref = _moorpy_fairlead(path)
    if anchor_x > -500:
        # slack: the top chain hangs straight down onto the seabed, H ~ 0, and the fairlead
        # carries the hanging length's weight; a lumped-mass mesh resolves where the chain
        # meets the seabed only to an element: at most half an element's weight
        assert abs(ours - ref) < 0.5 * W_TOP_CHAIN * TOP_ELEMENT_M
    else:
        assert ours == pytest.approx(ref, rel=0.01)


@pytest.mark.parametrize("seed", range(4))
def test_free_points_far_from_equilibrium_give_the_same_solution(tmp_path, seed):
    rng = np.random.default_rng(seed)
    straight = _ours(_deck(tmp_path, -520.0))[1]
    p2 = (rng.uniform(-520, 0), rng.uniform(-60, 60), rng.uniform(-150, -5))
    p3 = (rng.uniform(-520, 0), rng.uniform(-60, 60), rng.uniform(-150, -5))
    path = _deck(tmp_path, -520.0, p2, p3)
    ms, ours = _ours(path)
    assert ms.statics_residual_n < 1.0
    assert ours == pytest.approx(straight, rel=1e-4)
    assert ours == pytest.approx(_moorpy_fairlead(path), rel=0.01)


def test_relaxation_alone_reaches_the_equilibrium(tmp_path):
    """The fallback by itself: from the straight-line start of a slack line (every element in
    compression, where Newton has no stiffness to work with) the relaxation brings the
    residual from the line's whole weight down to a few newtons."""
    ms = MooringSystem(read_deck(_deck(tmp_path, -450.0)))
    ms._set_coupled(ms.coupled_x0)
    zeros = np.zeros_like(ms.V)
    before = float(np.linalg.norm(ms.evaluator.evaluate(ms.X, zeros, jacobian=False)[0][ms.free]))
    after = ms.relax(tolerance_n=50.0)
    assert before > 1e5 and after < 50.0
