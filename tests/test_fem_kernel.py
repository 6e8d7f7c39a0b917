"""The compiled kernel computes the same forces, residual and Jacobian as the numpy reference,
with every branch live: accelerations (added mass in the residual), a current (drag relative
to the water) and seabed friction on sliding nodes in contact."""
import dataclasses

import numpy as np
import pytest

from rthmt_mj.fem.banded import DIAG
from rthmt_mj.fem.kernels import residual_jacobian
from rthmt_mj.fem.system import MooringSystem
from tests.fem_helpers import TWO_LINE

CURRENT = ((0.0, 1.0), (150.0, 0.5), (300.0, 0.2))  # depth below the surface (m), speed (m/s)


@pytest.mark.parametrize("current", [(), CURRENT])
@pytest.mark.parametrize("hydro_directions", ["element", "node"])
def test_kernel_matches_numpy_evaluator(current, hydro_directions):
    ms = MooringSystem.from_moordyn(TWO_LINE, friction=True, hydro_directions=hydro_directions)
    # the thesis' seabed friction 0.6 (appendix B), a sheared current 30 deg off x
    env = dataclasses.replace(ms.env, current_profile=current, current_heading_deg=30.0,
                              friction_coefficient=0.6)
    ms.env = ms.evaluator.env = env
    ms._setup_kernel()  # the kernel's arguments carry the friction coefficient
    assert env.friction_coefficient > 0
    ms.initialize()
    rng = np.random.default_rng(1)
    free = (ms.mesh.kind == 1)[:, None]
    X = ms.X + rng.normal(0, 0.05, ms.X.shape) * free
    V = rng.normal(0, 0.3, ms.X.shape) * free
    A = rng.normal(0, 0.5, ms.X.shape) * free
    ev = ms.evaluator
    th = ev.tangents(ms.X)
    eng = ev.damper_engagement(ms.X)
    in_contact = (eng > 0) & free[:, 0]
    assert in_contact.sum() > 5  # the seabed branch (and its friction) is exercised
    F_ref, T_ref, (Ke, Ce, Kloc, Cloc, Mloc) = ev.evaluate(X, V, True, th, eng)
    U = ms._current(X)
    assert (np.abs(U).max() > 0.1) == bool(current)
    cg, c0 = 3.0, 40.0
    ab_ref = ms.assembler.assemble(Ke + cg * Ce, Kloc + cg * Cloc + c0 * Mloc)
    # residual M A - F with the nodes' mass and added mass
    R_ref = (np.einsum("nij,nj->ni", Mloc, A) - F_ref)[ms.free]
    F, T, R, ab = (np.zeros_like(X), np.zeros(len(ms.mesh.L0)),
                   np.zeros((len(ms.free), 3)), np.zeros_like(ab_ref))
    residual_jacobian(X, V, A, th, eng, U, *ms._kernel_args, True, 1.0, cg, c0,
                      F, T, R, ab)
    np.testing.assert_allclose(F, F_ref, rtol=1e-9, atol=1e-6)
    np.testing.assert_allclose(T, T_ref, rtol=1e-9, atol=1e-6)
    np.testing.assert_allclose(R, R_ref, rtol=1e-9, atol=1e-6)
    scale = np.abs(ab_ref[DIAG]).max()
    np.testing.assert_allclose(ab, ab_ref, rtol=1e-9, atol=1e-9 * scale)
    # the branches are not idle: friction, current and added mass change the residual
    assert np.abs(R_ref + F_ref[ms.free]).max() > 1e3


def test_band_lu_is_lapacks_to_round_off():
    """The compiled banded LU and solve of the Newmark step (kernels.band_factor, band_solve)
    give scipy's dgbtrf/dgbtrs results: the same pivots, the factors and the solution to
    round-off. (Bit for bit held only for one OpenBLAS build's fused multiply-adds: not a
    property of the FEM, and not one a suite on every release pyproject allows can test.)"""
    from scipy.linalg import lapack

    from rthmt_mj.fem.kernels import band_factor, band_solve

    ms = MooringSystem.from_moordyn(TWO_LINE)
    ms.initialize()
    rng = np.random.default_rng(2)
    free = (ms.mesh.kind == 1)[:, None]
    X = ms.X + rng.normal(0, 0.05, ms.X.shape) * free
    V = rng.normal(0, 0.3, ms.X.shape) * free
    th, eng = ms.evaluator.tangents(ms.X), ms.evaluator.damper_engagement(ms.X)
    F, T, R, ab = ms._work
    residual_jacobian(X, V, V, th, eng, ms._current(X), *ms._kernel_args, True, 1.0, 300.0,
                      4000.0, F, T, R, ab)
    lu_ref, piv_ref, info = lapack.dgbtrf(ab.copy(order="F"), 5, 5)
    rhs = -R.ravel()
    x_ref = lapack.dgbtrs(lu_ref, 5, 5, rhs, piv_ref)[0]
    lu, piv = ab.copy(order="F"), np.zeros(ab.shape[1], dtype=np.int64)
    assert band_factor(lu, 5, 5, piv) == info == 0
    x = rhs.copy()
    band_solve(lu, 5, 5, piv, x)
    assert np.array_equal(piv, piv_ref)
    # the factors: each entry to 1e-12 of the band's largest (a few ulp per elimination step
    # over the band's 11 rows, far below the 1e-5 m Newton tolerance they serve)
    np.testing.assert_allclose(lu, lu_ref, rtol=0.0, atol=1e-12 * np.abs(lu_ref).max())
    np.testing.assert_allclose(x, x_ref, rtol=1e-10, atol=1e-14 * np.abs(x_ref).max())
    assert np.abs(x).max() > 0  # a real solve, not zeros
    ab_singular = ab.copy(order="F")
    ab_singular[:, 7] = 0.0
    assert band_factor(ab_singular, 5, 5, piv) == 8  # the first zero pivot, 1-based


def _newmark_matrix(seed: int):
    """The Newmark step's banded matrix cK K + cC C + cM M of the 2-line deck at a perturbed
    state (nodes moved and moving, some pressed into the seabed)."""
    ms = MooringSystem.from_moordyn(TWO_LINE)
    ms.initialize()
    rng = np.random.default_rng(seed)
    free = (ms.mesh.kind == 1)[:, None]
    X = ms.X + rng.normal(0, 0.05, ms.X.shape) * free
    V = rng.normal(0, 0.3, ms.X.shape) * free
    th, eng = ms.evaluator.tangents(ms.X), ms.evaluator.damper_engagement(ms.X)
    F, T, R, ab = ms._work
    residual_jacobian(X, V, V, th, eng, ms._current(X), *ms._kernel_args, True, 1.0, 300.0,
                      4000.0, F, T, R, ab)
    return ab.copy(order="F"), -R.ravel()


def _dense(ab, kl=5, ku=5):
    n = ab.shape[1]
    out = np.zeros((n, n))
    for j in range(n):
        for i in range(max(0, j - ku), min(n, j + kl + 1)):
            out[i, j] = ab[kl + ku + i - j, j]
    return out


def test_newmark_matrix_is_symmetric_positive_definite_and_cholesky_is_lapacks():
    """The Newmark step factors its matrix by a banded Cholesky (kernels.band_cholesky, issue
    33: a third of the LU's work), which needs it symmetric positive definite: checked on the
    assembled matrix (dense, eigenvalues), and the factor and solve against scipy's
    dpbtrf/dpbtrs to round-off; a matrix that is not positive definite is refused at its
    first bad pivot."""
    from scipy.linalg import cho_solve_banded, cholesky_banded

    from rthmt_mj.fem.kernels import band_cholesky, band_cholesky_solve

    for seed in (2, 5):
        ab, rhs = _newmark_matrix(seed)
        dense = _dense(ab)
        # assembled symmetric to round-off (the blocks are added in element order)
        np.testing.assert_allclose(dense, dense.T, rtol=0, atol=1e-14 * np.abs(dense).max())
        assert np.linalg.eigvalsh(dense).min() > 0
        lower = ab[10:16].copy()  # LAPACK's lower band storage: A[i, j] at [i - j, j]
        c_ref = cholesky_banded(lower, lower=True)
        x_ref = cho_solve_banded((c_ref, True), rhs)
        fac, dinv = ab.copy(order="F"), np.zeros(ab.shape[1])
        assert band_cholesky(fac, 5, dinv) == 0
        np.testing.assert_allclose(dinv, 1 / c_ref[0], rtol=1e-12)
        np.testing.assert_allclose(fac[10:16], c_ref, rtol=0.0,
                                   atol=1e-12 * np.abs(c_ref).max())
        x = rhs.copy()
        band_cholesky_solve(fac, 5, dinv, x)
        np.testing.assert_allclose(x, x_ref, rtol=1e-10, atol=1e-14 * np.abs(x_ref).max())
        np.testing.assert_allclose(dense @ x, rhs, rtol=0, atol=1e-9 * np.abs(rhs).max())
    bad = ab.copy(order="F")
    bad[10, 7] = -1.0  # a negative diagonal entry
    assert band_cholesky(bad, 5, dinv) == 8  # the first bad pivot, 1-based


@pytest.mark.parametrize("n", [1, 4, 6, 7, 40])
def test_cholesky_of_any_size_solves_a_random_band_system(n):
    """band_cholesky and its solve at sizes where the unrolled rows (kd = 5) are all, some or
    none of the matrix: the solution of a random SPD band matrix to round-off."""
    from rthmt_mj.fem.kernels import band_cholesky, band_cholesky_solve

    rng = np.random.default_rng(n)
    dense = np.zeros((n, n))
    for i in range(n):
        for j in range(max(0, i - 5), i + 1):
            dense[i, j] = dense[j, i] = rng.normal()
    dense += np.eye(n) * (np.abs(dense).sum(axis=1).max() + 1.0)  # diagonally dominant
    ab = np.zeros((16, n), order="F")
    for j in range(n):
        for i in range(j, min(n, j + 6)):
            ab[10 + i - j, j] = dense[i, j]
    rhs = rng.normal(size=n)
    dinv = np.zeros(n)
    assert band_cholesky(ab, 5, dinv) == 0
    x = rhs.copy()
    band_cholesky_solve(ab, 5, dinv, x)
    np.testing.assert_allclose(x, np.linalg.solve(dense, rhs), rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("current", [(), CURRENT])
def test_statics_evaluation_is_the_numpy_evaluators(current):
    """Start statics runs on the compiled kernel at rest (MooringSystem._static_evaluate):
    its force and stiffness are the numpy Evaluator's evaluate(X, 0) and assembled K_e, K_loc
    (what solve_statics used before issue 33), with a current's drag on the resting line."""
    ms = MooringSystem.from_moordyn(TWO_LINE)
    env = dataclasses.replace(ms.env, current_profile=current, current_heading_deg=30.0)
    ms.env = ms.evaluator.env = env
    ms._setup_kernel()
    ms.initialize()
    rng = np.random.default_rng(2)
    X = ms.X + rng.normal(0, 0.05, ms.X.shape) * (ms.mesh.kind == 1)[:, None]
    F_ref, T_ref, (Ke, _, Kloc, _, _) = ms.evaluator.evaluate(X, np.zeros_like(X))
    ab_ref = ms.assembler.assemble(Ke, Kloc)
    F, T, ab = ms._static_evaluate(X)
    np.testing.assert_allclose(F, F_ref, rtol=1e-9, atol=1e-6)
    np.testing.assert_allclose(T, T_ref, rtol=1e-9, atol=1e-6)
    np.testing.assert_allclose(ab, ab_ref, rtol=1e-9, atol=1e-9 * np.abs(ab_ref[DIAG]).max())
    # off the equilibrium the force is not small (the comparison is not of zeros)
    assert np.abs(F[ms.free]).max() > 1e3


def test_hydro_directions_are_the_neighbours_chord_inside_a_line_and_own_at_deck_points():
    """MoorDyn's node tangent (Line.cpp: q of node i from node i-1 to i+1; a line's end nodes
    take their end segment's), computed here from the chains' node lists, against
    Evaluator.tangents with hydro_directions="node"; at an in-line deck point (the buoy) each
    half keeps its own element's direction, as each MoorDyn line's end node does. "element":
    every half its element's direction."""
    from tests.fem_helpers import ROOT

    deck = ROOT / "studies" / "decks" / "family" / "buoyed_300.txt"
    ms = MooringSystem.from_moordyn(deck, hydro_directions="node")
    ms.initialize()
    X, m = ms.X, ms.mesh
    th = ms.evaluator.tangents(X)
    unit = lambda d: d / np.linalg.norm(d)  # noqa: E731
    checked_inner = checked_point = 0
    for chain in m.chains:
        nodes = chain.nodes
        for k, e in enumerate(chain.elements):
            own = unit(X[m.b[e]] - X[m.a[e]])
            for end, i in ((0, k), (1, k + 1)):
                n = nodes[i]
                inner = m.point_of_node[n] < 0 and 0 < i < len(nodes) - 1
                want = unit(X[nodes[i + 1]] - X[nodes[i - 1]]) if inner else own
                np.testing.assert_allclose(th[e, end], want, atol=1e-12)
                checked_inner += inner
                checked_point += (not inner) and 0 < i < len(nodes) - 1
    assert checked_inner > 100 and checked_point >= 6  # the buoys and in-line joints
    # on a sagging line the two differ
    own = ms.evaluator.tangents(X)
    ms_e = MooringSystem.from_moordyn(deck, hydro_directions="element")
    th_e = ms_e.evaluator.tangents(X)
    np.testing.assert_allclose(th_e[:, 0], th_e[:, 1])
    assert np.abs(own - th_e).max() > 1e-3
    with pytest.raises(ValueError, match="hydro_directions"):
        MooringSystem.from_moordyn(deck, hydro_directions="segment")
