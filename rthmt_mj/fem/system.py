"""MooringSystem: the API in the spirit of MoorDyn's, full scale SI.

    ms = MooringSystem.from_moordyn("deck.txt")
    f = ms.initialize(x_coupled)          # static equilibrium, forces on the coupled points
    f = ms.step(x, v, t, dt)              # x, v at time t, moved on linearly over dt (as MoorDyn)
    ms.fairlead_tensions(); ms.node_positions(line)

Time integration is Newmark (default beta = 1/3.9, gamma = 0.505, RIFLEX's settings in thesis
5.2.11) with Newton iterations on the banded free-DOF system, so the step is set by accuracy,
not by the axial wave speed.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import RthmtError
from .bodies import BodyCoupling
from .banded import DIAG, BandedAssembler, SolverError, factor, solve
from .kernels import (gather_coupled, lagged_state, move_coupled, newmark_newton,
                      residual_jacobian)
from .catenary import solve_catenary
from .deck import Deck, read_deck
from .forces import Environment, Evaluator
from .model import COUPLED, FREE, build_mesh


def translate(x0: np.ndarray, offset, velocity=0.0, axis: int = 0):
    """Coupled points ``x0`` (n, 3) moved rigidly by ``offset`` along ``axis`` and their
    velocity (n, 3): the prescribed motion of the analyses, the loops and the bridge. A
    sequence ``offset`` (and ``velocity``) moves along x, y[, z] from ``axis`` on."""
    x = np.array(x0, dtype=float).reshape(-1, 3)
    v = np.zeros_like(x)
    if not isinstance(offset, float) and np.ndim(offset):  # (a float: the loops' fast path)
        k = len(offset)
        x[:, axis:axis + k] += offset
        v[:, axis:axis + k] = velocity
    else:
        x[:, axis] += offset
        v[:, axis] = velocity
    return x, v


# Dynamic-relaxation fallback of the statics [assumption: mass-proportional damping 0.3 /s is
# near critical for the slowest line modes (periods of 20-60 s); 0.2 s steps (implicit, so
# stable); 900 s simulated is some 40 e-folds of the faster modes]
RELAX_DAMPING_PER_S = 0.3
RELAX_STEP_S = 0.2
RELAX_DURATION_S = 900.0


class FEMDivergence(RthmtError):
    """Newton did not converge, or the state became non-finite."""


@dataclass(frozen=True)
class Integration:
    beta: float = 1 / 3.9
    gamma: float = 0.505
    tolerance_m: float = 1e-5  # Newton correction, 0.01 mm
    # and on the velocity that correction implies, gamma / (beta dt) * dx: at small steps a
    # 1e-5 m correction is a large velocity error (0.02 m/s at dt = 1 ms), which corrupts the
    # seabed friction's creep branch (below 0.01 m/s; tests/test_fem_seabed_friction.py).
    # Off by default [choice: at the loop's step (0.004 s model, about 0.03 s full scale) the
    # error is below 1e-3 m/s and the extra iterations would slow the 1 ms loop]
    velocity_tolerance_m_per_s: float = math.inf
    max_iterations: int = 20
    # a step starts from the previous step's factored Jacobian (same dt; refreshed at its
    # fourth iteration) instead of factoring a new one [choice, issue 22: the Jacobian and its
    # factorization were 60 % of a step's CPU time; the iterations run to the same correction
    # tolerance; False factors on each step's first iteration, as before]
    reuse_factorization: bool = True


class MooringSystem(BodyCoupling):
    def __init__(self, deck: Deck, segments_scale: float = 1.0, elements_per_line: int | None = None,
                 integration: Integration = Integration(), friction: bool = True,
                 rayleigh_mass_per_s: float = 0.0, rayleigh_stiffness_s: float = 0.0,
                 hydro_directions: str = "element"):
        self.deck = deck
        self.mesh = build_mesh(deck, segments_scale, elements_per_line)
        self.env = Environment(deck.depth_m, deck.rho_kg_m3, deck.g_m_s2, deck.kbot_pa_per_m,
                               deck.cbot_pa_s_per_m,
                               deck.friction_coefficient if friction else 0.0,
                               tuple(deck.current_profile), deck.current_heading_deg,
                               rayleigh_mass_per_s=rayleigh_mass_per_s,
                               rayleigh_stiffness_s=rayleigh_stiffness_s,
                               hydro_directions=hydro_directions)
        self.evaluator = Evaluator(self.mesh, self.env)
        self.assembler = BandedAssembler(self.mesh)
        self.integration = integration
        n = len(self.mesh.X0)
        self.X = self.mesh.X0.copy()
        self.V = np.zeros((n, 3))
        self.A = np.zeros((n, 3))
        self.T = np.zeros(len(self.mesh.L0))
        self.time_s = 0.0
        self.free = self.assembler.free_nodes
        self.coupled_x0 = np.concatenate([self.mesh.X0[nodes[0]] for nodes in self.mesh.coupled_nodes])
        self._breaks: list[tuple[int, float]] = []
        self.F = np.zeros((n, 3))
        m = self.mesh
        self._coupled_elements = [[int(np.flatnonzero((m.a == node) | (m.b == node))[0])
                                   for node in nodes] for nodes in m.coupled_nodes]
        # the same, flat (node, its end element, its coupled point), for the compiled gather
        self._cp_nodes = np.array([n for nodes in m.coupled_nodes for n in nodes], dtype=np.int64)
        self._cp_elements = np.array([e for els in self._coupled_elements for e in els],
                                     dtype=np.int64)
        self._cp_point = np.array([k for k, nodes in enumerate(m.coupled_nodes) for _ in nodes],
                                  dtype=np.int64)
        self.iterations_last = 0
        self.substeps_taken = 0  # steps that were split for Newton's sake
        self._setup_kernel()
        self._setup_bodies()

    def _setup_kernel(self) -> None:
        ev, m, env = self.evaluator, self.mesh, self.env
        from .forces import SEABED_BLEND_M, SLACK_STRAIN

        nn, ne = len(m.X0), len(m.L0)
        nfree = len(self.free)
        self._kernel_args = (
            m.a, m.b, m.L0, m.EA, ev.ba, ev.k_drag_n, ev.k_drag_t, ev.madd_n, ev.madd_t,
            ev.node_weight, ev.contact_area, ev.node_mass_iso, m.node_cda,
            self.assembler.dof_node, ev.broken, env.depth_m, env.rho_kg_m3,
            env.kbot_pa_per_m, env.cbot_pa_s_per_m, env.friction_coefficient,
            env.friction_velocity_m_per_s, env.rayleigh_mass_per_s, SLACK_STRAIN,
            SEABED_BLEND_M)
        # the banded Jacobian in Fortran order (LAPACK's layout), factored in place
        self._work = (np.zeros((nn, 3)), np.zeros(ne), np.zeros((nfree, 3)),
                      np.zeros((16, 3 * nfree), order="F"))
        # the Cholesky factor's inverse diagonal, right-hand side, Xn, Vn, An, Xf of
        # newmark_newton
        self._newmark = (np.zeros(3 * nfree), np.zeros(3 * nfree),
                         *(np.zeros((nfree, 3)) for _ in range(4)))
        self._no_current = np.zeros((nn, 3))
        self._lag = (np.zeros((ne, 2, 3)), np.zeros(nn))
        self._saved = tuple(np.zeros((nn, 3)) for _ in range(3))  # step's start X, V, A
        # what the factorization in self._work's ab was made for: (dt, kernel arguments);
        # None when it is stale (a new equilibrium, a broken line, a failed step)
        self._lu_for = None
        self._seabed_blend = SEABED_BLEND_M

    def warm_up(self) -> None:
        """Load (or compile, the first time on a machine) the kernel before a timed loop;
        leaves the system at the deck's equilibrium."""
        x0 = self.coupled_x0
        self.initialize(x0)
        # the equilibrium kept and put back after the step: what a second initialize(x0)
        # computes again from the same start (issue 22: 0.1-0.3 s of start-up)
        kept = (self.X.copy(), self.T, self.F, self.statics_residual_n, self.iterations_last)
        self.step(x0, np.zeros_like(x0), 0.0, 0.01)
        X, self.T, self.F, self.statics_residual_n, self.iterations_last = kept
        self.X[:] = X
        self._lu_for = None
        self.V[:] = 0.0
        self.A[:] = 0.0
        self.time_s = 0.0

    def _current(self, X: np.ndarray) -> np.ndarray:
        from .forces import current_at

        U = current_at(self.env, X[:, 2])
        return self._no_current if U is None else U

    @classmethod
    def from_moordyn(cls, path: str | Path, **kwargs) -> "MooringSystem":
        return cls(read_deck(path), **kwargs)

    # ---------------------------------------------------------------- geometry helpers
    @property
    def n_coupled(self) -> int:
        return len(self.mesh.coupled_points)

    @property
    def n_lines(self) -> int:
        return len(self.mesh.chains)

    def _set_coupled(self, x: np.ndarray, v: np.ndarray | None = None) -> None:
        x = np.asarray(x, float).reshape(-1, 3)
        if len(x) != self.n_coupled:
            raise ValueError(f"expected {3 * self.n_coupled} coupled coordinates, got {x.size}")
        self.X[self._cp_nodes] = x[self._cp_point]
        if v is None:
            self.V[self._cp_nodes] = 0.0
        else:
            self.V[self._cp_nodes] = np.asarray(v, float).reshape(-1, 3)[self._cp_point]

    def coupled_forces(self) -> np.ndarray:
        """Force of the lines on each coupled point (3 per point, N): at each line end node the
        tension of the end element plus the node's share of weight, drag and seabed reaction,
        as MoorDyn reports it; a broken line gives nothing."""
        out = np.zeros((self.n_coupled, 3))
        gather_coupled(self.F, self._cp_nodes, self._cp_elements, self._cp_point,
                       self.evaluator.broken, out)
        return out.ravel()

    def _end_nodes(self, line: int) -> tuple[int, int]:
        """(fairlead node, anchor node) of mooring line ``line``."""
        nodes = self.mesh.chains[line].nodes
        if self._fairlead_is_last(line):
            return int(nodes[-1]), int(nodes[0])
        return int(nodes[0]), int(nodes[-1])

    def fairlead_tensions(self) -> np.ndarray:
        """Tension (N) at the fairlead (coupled) end of each mooring line, deck order: the
        magnitude of the line's force on its end point."""
        out = []
        for line in range(self.n_lines):
            node, _ = self._end_nodes(line)
            cut = self.evaluator.broken[self.mesh.chains[line].elements].any()
            out.append(0.0 if cut else float(np.linalg.norm(self.F[node])))
        return np.array(out)

    def anchor_tensions(self) -> np.ndarray:
        return np.array([float(np.linalg.norm(self.F[self._end_nodes(line)[1]]))
                         for line in range(self.n_lines)])

    def node_positions(self, line: int) -> np.ndarray:
        """(n, 3) node positions of mooring line ``line`` (0-based, anchor to fairlead)."""
        chain = self.mesh.chains[line]
        nodes = chain.nodes
        if self.mesh.kind[nodes[0]] == COUPLED and self.mesh.kind[nodes[-1]] != COUPLED:
            nodes = nodes[::-1]
        return self.X[nodes].copy()

    def node_tensions(self, line: int) -> np.ndarray:
        """Element tensions (N) of mooring line ``line``, anchor to fairlead."""
        chain = self.mesh.chains[line]
        ten = self.T[chain.elements]
        return (ten if self._fairlead_is_last(line) else ten[::-1]).copy()

    def break_line(self, line: int, at_time_s: float) -> None:
        """Cut mooring line ``line`` at its fairlead at ``at_time_s``."""
        if not 0 <= line < self.n_lines:
            raise ValueError(f"line {line} out of range 0..{self.n_lines - 1}")
        self._breaks.append((line, at_time_s))

    # ---------------------------------------------------------------- statics
    def _catenary_start(self) -> None:
        """Place each chain's nodes on an elastic catenary with its mean properties."""
        m, depth = self.mesh, self.env.depth_m
        for chain in m.chains:
            nodes, elems = chain.nodes, chain.elements
            p0, p1 = self.X[nodes[0]], self.X[nodes[-1]]
            low, high = (p0, p1) if p0[2] <= p1[2] else (p1, p0)
            order = 1 if p0[2] <= p1[2] else -1
            L = m.L0[elems].sum()
            w = max(float((m.w[elems] * m.L0[elems]).sum() / L), 1.0)
            EA = float(L / (m.L0[elems] / m.EA[elems]).sum())
            horiz = high[:2] - low[:2]
            X = float(np.linalg.norm(horiz))
            Z = float(high[2] - low[2])
            s = np.concatenate([[0.0], np.cumsum(m.L0[elems][::order])])
            try:
                if X <= 0:
                    raise ValueError
                sol = solve_catenary(X, Z, L, w, EA)
                x, z = sol.profile(s)
            except ValueError:
                x = s / L * X
                z = s / L * Z
            u = horiz / X if X > 0 else np.zeros(2)
            pts = np.zeros((len(s), 3))
            pts[:, :2] = low[:2] + x[:, None] * u
            pts[:, 2] = low[2] + z
            if order == -1:
                pts = pts[::-1]
            inner = m.kind[nodes] == FREE
            self.X[nodes[inner]] = pts[inner]
            # keep grounded nodes on the seabed
            below = self.X[nodes, 2] < -depth
            self.X[nodes[below], 2] = -depth

    def _static_evaluate(self, X: np.ndarray):
        """Forces (nn, 3), tensions and the stiffness (banded, free DOFs) at rest at ``X``, by
        the compiled kernel (rthmt_mj.fem.kernels.residual_jacobian with V = A = 0, cK = 1,
        cC = cM = 0: the numpy Evaluator's force and its stiffness blocks, K_e and the seabed's,
        assembled; tests/test_fem_kernel.py holds the two together) [issue 33: the numpy
        evaluation and assembly were 0.5-0.9 s of the 16-line deck's start statics]."""
        nn, ne = len(X), len(self.mesh.L0)
        th, engage = np.empty((ne, 2, 3)), np.empty(nn)
        ev = self.evaluator
        lagged_state(X, ev.hydro_from, ev.hydro_to, self.env.depth_m, self._seabed_blend, th,
                     engage)
        zeros = np.zeros((nn, 3))
        F, T = np.empty((nn, 3)), np.empty(ne)
        R = np.zeros((len(self.free), 3))
        ab = np.zeros_like(self._work[3])
        residual_jacobian(X, zeros, zeros, th, engage, self._current(X), *self._kernel_args,
                          True, 1.0, 0.0, 0.0, F, T, R, ab)
        return F, T, ab

    def solve_statics(self, tolerance_n: float = 1.0, max_iterations: int = 600) -> None:
        """Newton iterations with a Levenberg shift (lambda * nodal mass) on the free nodes,
        from the present positions; accepted when the residual's 2-norm falls. Converged
        when that norm is below ``tolerance_n`` (N)."""
        ev = self.evaluator
        free = self.free
        self.V[:] = 0.0
        mass = ev.node_mass_iso[free].repeat(3)
        lam = 1.0
        F, T, K = self._static_evaluate(self.X)
        res = float(np.linalg.norm(F[free]))
        for _ in range(max_iterations):
            if res < tolerance_n:
                break
            ab = K.copy(order="F")
            ab[DIAG] += lam * mass
            try:
                dx = solve(factor(ab), F[free].ravel())
            except SolverError:
                lam *= 4.0
                continue
            trial = self.X.copy()
            trial[free] += dx.reshape(-1, 3)
            F2, T2, K2 = self._static_evaluate(trial)
            res2 = float(np.linalg.norm(F2[free]))
            if np.isfinite(res2) and res2 < res:
                self.X, F, T, K, res = trial, F2, T2, K2, res2
                lam = max(lam * 0.2, 1e-12)
            else:
                lam *= 4.0
                if lam > 1e14:
                    break
        if not np.isfinite(res) or res > tolerance_n:
            raise FEMDivergence(f"statics did not converge (residual {res:.3g} N)")
        self.T = T
        self.F = F
        self.statics_residual_n = res

    def relax(self, duration_s: float = RELAX_DURATION_S, dt_s: float = RELAX_STEP_S,
              damping_per_s: float = RELAX_DAMPING_PER_S, tolerance_n: float = 1.0) -> float:
        """Dynamic relaxation, as MoorDyn's initial-condition solver: the lines' own dynamics
        with the coupled points held, mass-proportional damping ``damping_per_s`` and no seabed
        friction (statics has none), from the present positions until the static residual (N,
        2-norm over the free nodes) is below ``tolerance_n`` or ``duration_s`` has passed.
        Returns the residual. It does not get stuck where Newton does: at a slack element at
        the touchdown of a coarse mesh, or a line lying slack on the seabed."""
        args = list(self._kernel_args)
        saved = self._kernel_args
        args[-5] = 0.0  # friction coefficient
        args[-3] = damping_per_s  # Rayleigh mass damping
        self._kernel_args = tuple(args)
        x = np.concatenate([self.X[nodes[0]] for nodes in self.mesh.coupled_nodes])
        v = np.zeros_like(x)
        self.V[:] = 0.0
        self.A[:] = 0.0
        zeros = np.zeros_like(self.V)
        res = math.inf
        try:
            t = 0.0
            for i in range(int(math.ceil(duration_s / dt_s))):
                self.step(x, v, t, dt_s)
                t += dt_s
                if i % 10 == 9:
                    F, _, _ = self.evaluator.evaluate(self.X, zeros, jacobian=False)
                    res = float(np.linalg.norm(F[self.free]))
                    if not math.isfinite(res) or res < tolerance_n:
                        break
        finally:
            self._kernel_args = saved
            self.V[:] = 0.0
            self.A[:] = 0.0
            self.time_s = 0.0
        return res

    def initialize(self, x_coupled=None) -> np.ndarray:
        """Static equilibrium with the coupled points at ``x_coupled`` (default: the deck's).
        Newton from a catenary start; where Newton fails, dynamic relaxation from that start
        and Newton again from where the relaxation ends."""
        self._set_coupled(self.coupled_x0 if x_coupled is None else x_coupled)
        self._lu_for = None  # a run's steps do not depend on the steps before its start
        self._catenary_start()
        start = self.X.copy()
        try:
            self.solve_statics()
        except FEMDivergence as first:
            self.X = start
            try:
                self.relax()
                self.solve_statics()
            except FEMDivergence as exc:
                raise FEMDivergence(f"{first}; after dynamic relaxation: {exc}") from None
        self.V[:] = 0.0
        self.A[:] = 0.0
        self.time_s = 0.0
        return self.coupled_forces()

    def resolve_statics(self, x_coupled) -> np.ndarray:
        """Static equilibrium at new coupled positions, starting from the present state."""
        self._set_coupled(x_coupled)
        self._lu_for = None
        self.solve_statics()
        return self.coupled_forces()

    # ---------------------------------------------------------------- dynamics
    def step(self, x, v, t: float, dt: float, _depth: int = 0) -> np.ndarray:
        """Advance from t to t + dt with the coupled points moving from ``x`` at velocity ``v``
        (MoorDyn's convention); returns the forces on the coupled points (N, 3 per point).
        A step whose Newton iterations fail is retried as two half steps (up to 3 times)."""
        x = np.asarray(x, float)
        v = np.asarray(v, float)
        # the start state, for a retry: one buffer serves every depth, as a level restores it
        # right after its own _step fails, before any deeper call writes it
        saved = self._saved
        for keep, now in zip(saved, (self.X, self.V, self.A)):
            np.copyto(keep, now)
        try:
            return self._step(x, v, t, dt)
        except FEMDivergence:
            if _depth >= 3:
                raise
            for now, keep in zip((self.X, self.V, self.A), saved):
                np.copyto(now, keep)
            self.substeps_taken += 1
            self.step(x, v, t, dt / 2, _depth + 1)
            return self.step(x + v * dt / 2, v, t + dt / 2, dt / 2, _depth + 1)

    def _step(self, x, v, t: float, dt: float) -> np.ndarray:
        for line, when in self._breaks:
            if t + dt >= when:
                self._lu_for = None
                self.evaluator.broken[self.mesh.chains[line].elements[
                    [0, -1][int(self._fairlead_is_last(line))]]] = True
        if x.size != 3 * self.n_coupled or v.size != 3 * self.n_coupled:
            raise ValueError(f"expected {3 * self.n_coupled} coupled coordinates and "
                             f"velocities, got {x.size} and {v.size}")
        move_coupled(self.X, self.V, x.ravel(), v.ravel(), dt, self._cp_nodes, self._cp_point)
        it = self.integration
        X = self.X
        # directions and seabed contact lagged over the step (see Evaluator.evaluate)
        hydro_t, engage = self._lag
        lagged_state(X, self.evaluator.hydro_from, self.evaluator.hydro_to, self.env.depth_m,
                     self._seabed_blend, hydro_t, engage)
        U = self._current(X)
        F, T, R, ab = self._work
        lu_for = self._lu_for
        reuse = (it.reuse_factorization and lu_for is not None and lu_for[0] == dt
                 and lu_for[1] is self._kernel_args)
        self._lu_for = None
        # the Newton iterations, compiled (rthmt_mj/fem/kernels.py newmark_newton)
        status, iterations, step_size = newmark_newton(
            X, self.V, self.A, self.free, dt, it.beta, it.gamma, it.tolerance_m,
            it.velocity_tolerance_m_per_s, it.max_iterations, hydro_t, engage, U,
            *self._kernel_args, F, T, R, ab, *self._newmark, reuse)
        self.iterations_last = iterations
        if status == 1:
            self._lu_for = (dt, self._kernel_args)
        if status < 0:
            raise FEMDivergence(f"banded matrix not positive definite (Cholesky pivot "
                                f"{-status}) at t={t + dt:.3f} s")
        if status == 0:
            raise FEMDivergence(f"Newton did not converge at t={t + dt:.3f} s "
                                f"(last correction {step_size:.3g} m)")
        self.F, self.T = F.copy(), T.copy()
        self.time_s = t + dt
        return self.coupled_forces()

    def _fairlead_is_last(self, line: int) -> bool:
        chain = self.mesh.chains[line]
        return not (self.mesh.kind[chain.nodes[0]] == COUPLED
                    and self.mesh.kind[chain.nodes[-1]] != COUPLED)
