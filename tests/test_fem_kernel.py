"""The compiled kernel computes the same forces and Jacobian as the numpy reference."""
import numpy as np

from rthmt_mj.fem.banded import DIAG
from rthmt_mj.fem.kernels import residual_jacobian
from rthmt_mj.fem.system import MooringSystem
from tests.fem_helpers import TWO_LINE


def test_kernel_matches_numpy_evaluator():
    ms = MooringSystem.from_moordyn(TWO_LINE)
    ms.initialize()
    rng = np.random.default_rng(1)
    X = ms.X + rng.normal(0, 0.05, ms.X.shape) * (ms.mesh.kind == 1)[:, None]
    V = rng.normal(0, 0.3, ms.X.shape) * (ms.mesh.kind == 1)[:, None]
    A = np.zeros_like(X)
    ev = ms.evaluator
    th = ev.tangents(ms.X)
    eng = ev.damper_engagement(ms.X)
    F_ref, T_ref, (Ke, Ce, Kloc, Cloc, Mloc) = ev.evaluate(X, V, True, th, eng)
    cg, c0 = 3.0, 40.0
    ab_ref = ms.assembler.assemble(Ke + cg * Ce, Kloc + cg * Cloc + c0 * Mloc)
    F, T, R, ab = (np.zeros_like(X), np.zeros(len(ms.mesh.L0)),
                   np.zeros((len(ms.free), 3)), np.zeros_like(ab_ref))
    residual_jacobian(X, V, A, th, eng, np.zeros_like(X), *ms._kernel_args, True, 1.0, cg, c0,
                      F, T, R, ab)
    np.testing.assert_allclose(F, F_ref, rtol=1e-9, atol=1e-6)
    np.testing.assert_allclose(T, T_ref, rtol=1e-9, atol=1e-6)
    np.testing.assert_allclose(R, -F_ref[ms.free], rtol=1e-9, atol=1e-6)
    scale = np.abs(ab_ref[DIAG]).max()
    np.testing.assert_allclose(ab, ab_ref, rtol=1e-9, atol=1e-9 * scale)
