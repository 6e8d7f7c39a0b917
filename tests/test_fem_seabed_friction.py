"""Seabed friction (issue 14 item 1): a chain dragged along the seabed, against a hand
calculation.

A chain of length L lies straight on the seabed between a coupled end C and a free point P; a
light, soft rope ties P to an anchor behind it, so that the statics are determinate (friction
does not act in statics: without the rope nothing holds P); its tension is read from the model
and subtracted. C is pulled away from P along the chain at a constant speed v after a smooth
start; drag and added mass are zero. Hand calculation, with the model's
regularized Coulomb law f = mu F_n min(v / v0, 1) per node (v0 = 0.01 m/s, forces.Environment):

* slip (v >> v0): the pull is mu w (L - l/2) (the half element l/2 at C hangs on the prescribed
  point, not on the seabed), and the tension grows linearly from P, T(s) = mu w s;
* stick (v < v0): the regularized law's creep branch, pull = mu w L v / v0 — the model's
  static friction is a stiff viscous damper below v0 (as MoorDyn's FricDamp), never a lock.
"""
import numpy as np
import pytest

from rthmt_mj.fem.deck import read_deck
from rthmt_mj.fem.system import Integration, MooringSystem

MU = 0.6
V0 = 0.01  # m/s, forces.Environment.friction_velocity_m_per_s
DEPTH, L, W_CHAIN = 100.0, 50.0, None
DIAM, MASS = 0.1, 100.0
RHO, G = 1025.0, 9.80665
ROPE_D, ROPE_M, ROPE_L, ROPE_SEGS = 0.01, 0.1, 199.5, 10
ROPE_ANCHOR_X = -250.0

DECK = f"""--------------------- MoorDyn Input File ------------------------------------
a chain dragged along the seabed (friction hand calculation)
---------------------- LINE TYPES --------------------------------------------
TypeName  Diam     Mass/m   EA     BA/-zeta  EI  Cd  Ca  CdAx  CaAx
(name)    (m)      (kg/m)   (N)    (N-s/-)   (-) (-) (-) (-)   (-)
chain     {DIAM}   {MASS}   1.0e9  -1.0      0   0   0   0     0
rope      {ROPE_D} {ROPE_M} 1.0e5  -1.0      0   0   0   0     0
---------------------- POINTS --------------------------------
ID  Attachment  X      Y    Z       Mass  Volume  CdA  Ca
(#) (-)         (m)    (m)  (m)     (kg)  (m^3)   (m2) (-)
1   Coupled     0      0    -{DEPTH}  0     0       0    0
2   Free        -{L}   0    -{DEPTH}  0     0       0    0
3   Fixed       {ROPE_ANCHOR_X}  0    -{DEPTH}  0     0       0    0
---------------------- LINES --------------------------------------
ID  LineType  AttachA  AttachB  UnstrLen  NumSegs  Outputs
(#) (name)    (#)      (#)      (m)       (-)      (-)
1   chain     2        1        {L}       10       -
2   rope      2        3        {ROPE_L}  {ROPE_SEGS}  -
---------------------- OPTIONS -----------------------------------------
{DEPTH}   WtrDpth
{MU}      FrictionCoefficient
------------------------- need this line -------------------------------------
"""


def _weights():
    w_chain = (MASS - RHO * np.pi / 4 * DIAM ** 2) * G
    w_rope = (ROPE_M - RHO * np.pi / 4 * ROPE_D ** 2) * G
    # the free nodes carry the chain but the half element at C (held by the prescribed point,
    # not by the seabed) and, at P, half a rope element
    return w_chain, w_chain * (L - L / 10 / 2) + w_rope * ROPE_L / ROPE_SEGS / 2


def _drag(tmp_path, speed, duration_s, friction=True, dt=0.02, start_s=2.0, v_tol=1e-5):
    path = tmp_path / "drag.txt"
    path.write_text(DECK)
    # Newton converged on the velocity too: the creep branch lives below v0 = 0.01 m/s
    ms = MooringSystem(read_deck(path), friction=friction,
                       integration=Integration(velocity_tolerance_m_per_s=v_tol,
                                               max_iterations=60))
    ms.initialize()
    x0 = ms.coupled_x0.copy()
    t, x = 0.0, 0.0
    forces = []
    while t < duration_s - 1e-9:
        # velocity ramps smoothly to ``speed`` over start_s, then stays
        te = t + dt
        r = 1.0 if te >= start_s else 0.5 * (1 - np.cos(np.pi * te / start_s))
        v = speed * r
        xs = x0.copy()
        xs[0] += x
        vel = np.zeros(3)
        vel[0] = v
        f = ms.step(xs, vel, t, dt)
        x += v * dt
        t = te
        forces.append(f[0])
    return ms, np.array(forces)


def _rope_tension(ms):
    """Tension of the rope element at P (the rope is the chain of mesh elements that starts
    at the anchor)."""
    for chain in ms.mesh.chains:
        if len(chain.deck_lines) == 2:
            rope_first = chain.deck_lines[0] == 1
            elements = chain.elements
            n_rope = ROPE_SEGS
            return float(ms.T[elements[n_rope - 1]] if rope_first else ms.T[elements[-n_rope]])
    raise AssertionError("no two-line chain")


def test_slip_pull_is_mu_times_weight_and_tension_grows_linearly(tmp_path):
    w_chain, weight = _weights()
    speed = 0.2  # 20 v0: well in the slip branch
    ms, fx = _drag(tmp_path, speed, 3.0, start_s=1.0)
    rope = _rope_tension(ms)
    assert rope < 0.05 * MU * weight  # a small correction, not the result
    pull = -fx[-1]  # force of the line on C opposes the motion
    assert pull - rope == pytest.approx(MU * weight, rel=0.01)
    # tension along the chain: T(s) = mu w s from P (the rope adds its half element at P)
    tension = ms.T[ms.mesh.deck_line_of_element == 0]
    rope_share = weight - w_chain * L
    s_mid = (np.arange(len(tension)) + 0.5) * (L / len(tension))
    expected = MU * (w_chain * s_mid + rope_share) + rope
    if abs(tension[0] - expected[0]) > abs(tension[-1] - expected[0]):
        tension = tension[::-1]
    # each element's tension lies between the node values around it (lumped friction)
    assert np.allclose(tension, expected, rtol=0.0, atol=MU * w_chain * L / len(tension))


def test_stick_branch_is_the_regularized_creep(tmp_path):
    _, weight = _weights()
    speed = 0.002  # v0 / 5
    for dt in (0.02, 0.001):  # the same at the FEM's step and at a fine one
        ms, fx = _drag(tmp_path, speed, 4.0, dt=dt)
        assert -fx[-1] - _rope_tension(ms) == pytest.approx(MU * weight * speed / V0, rel=0.01)


def test_without_friction_nothing_holds_the_chain(tmp_path):
    _, weight = _weights()
    ms, fx = _drag(tmp_path, 0.2, 3.0, friction=False, start_s=1.0)
    assert abs(-fx[-1] - _rope_tension(ms)) < 0.01 * MU * weight


def test_asgard_decks_set_the_thesis_friction():
    from tests.fem_helpers import SIXTEEN_LINE, TWO_LINE

    for deck in (TWO_LINE, SIXTEEN_LINE):
        d = read_deck(deck)
        assert d.friction_coefficient == 0.6
        # MoorDyn's FricDamp is set so that its slope mu FricDamp is ours, mu F_n / v0, on a
        # bottom-chain node (make_asgard_decks.py)
        w = (d.line_types["bottom_chain"].mass_per_m_kg
             - RHO * np.pi / 4 * d.line_types["bottom_chain"].diameter_m ** 2) * G
        assert float(d.options["fricdamp"]) == pytest.approx(w * 1340.0 / 70 / V0, rel=0.01)
