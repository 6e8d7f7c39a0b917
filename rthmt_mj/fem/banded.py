"""Assembly of the free-DOF Jacobian into LAPACK banded storage (half-bandwidth 5), with a
factorization that can be reused over Newton iterations (dgbtrf / dgbtrs)."""
from __future__ import annotations

import numpy as np

from .kernels import band_factor, band_solve
from .model import FREE, Mesh

BW = 5  # 3 DOFs per node, coupling to the next node only
DIAG = 2 * BW  # row of the main diagonal in LAPACK's (3 BW + 1)-row storage


class SolverError(Exception):
    pass


# The compiled dgbtf2/dgbtrs of the Newmark step (kernels.band_factor, band_solve: scipy's
# dgbtrf/dgbtrs results bit for bit, tests/test_fem_kernel.py), not scipy.linalg.lapack: its
# import was about 0.4 s of every run's start-up (issue 22).
def factor(ab: np.ndarray):
    """LU of ``ab`` (Fortran order, 3 BW + 1 rows), in place."""
    lu = ab if ab.flags.f_contiguous else np.asfortranarray(ab)
    piv = np.zeros(lu.shape[1], dtype=np.int64)
    info = band_factor(lu, BW, BW, piv)
    if info != 0:
        raise SolverError(f"singular banded matrix (dgbtrf info {info})")
    return lu, piv


def solve(lu_piv, rhs: np.ndarray) -> np.ndarray:
    lu, piv = lu_piv
    x = np.array(rhs, dtype=float)
    band_solve(lu, BW, BW, piv, x)
    return x


class BandedAssembler:
    def __init__(self, mesh: Mesh):
        free = np.flatnonzero(mesh.kind == FREE)
        self.free_nodes = free
        dof_node = -np.ones(len(mesh.kind), dtype=int)
        dof_node[free] = np.arange(len(free))
        self.dof_node = dof_node
        self.ndof = 3 * len(free)
        r, c = np.meshgrid(np.arange(3), np.arange(3), indexing="ij")
        r, c = r.ravel(), c.ravel()
        # diagonal blocks of the free nodes
        base = 3 * np.arange(len(free))
        self.diag_rows = (DIAG + r[None, :] - c[None, :]).repeat(len(free), 0).ravel()
        self.diag_cols = (base[:, None] + c[None, :]).ravel()
        # element blocks: both ends free -> off-diagonal blocks
        ka, kb = dof_node[mesh.a], dof_node[mesh.b]
        both = (ka >= 0) & (kb >= 0)
        self.both = np.flatnonzero(both)
        ia, ib = 3 * ka[both], 3 * kb[both]
        if np.any(np.abs(ia - ib) != 3):
            raise ValueError("mesh nodes are not numbered along the chains")
        rows_ab = ia[:, None] + r[None, :]
        cols_ab = ib[:, None] + c[None, :]
        self.off_rows = (DIAG + rows_ab - cols_ab).ravel()
        self.off_cols = cols_ab.ravel()
        rows_ba = ib[:, None] + r[None, :]
        cols_ba = ia[:, None] + c[None, :]
        self.offT_rows = (DIAG + rows_ba - cols_ba).ravel()
        self.offT_cols = cols_ba.ravel()
        self.ab = np.zeros((3 * BW + 1, self.ndof), order="F")
        # each free node is end a of at most one element and end b of at most one
        self.a_free = np.flatnonzero(ka >= 0)
        self.b_free = np.flatnonzero(kb >= 0)
        self.a_node = ka[self.a_free]
        self.b_node = kb[self.b_free]

    def assemble(self, G: np.ndarray, node_blocks: np.ndarray) -> np.ndarray:
        """G: (ne, 3, 3) element blocks (+ on both diagonals, - off), node_blocks: (nn, 3, 3)."""
        g9 = G.reshape(-1, 9)
        diag = node_blocks[self.free_nodes].reshape(-1, 9)
        diag[self.a_node] += g9[self.a_free]
        diag[self.b_node] += g9[self.b_free]
        ab = np.zeros_like(self.ab)
        ab[self.diag_rows, self.diag_cols] = diag.ravel()
        gb = G[self.both]
        ab[self.off_rows, self.off_cols] = -gb.reshape(-1)
        ab[self.offT_rows, self.offT_cols] = -gb.transpose(0, 2, 1).reshape(-1)
        return ab
