"""Compiled (numba) kernel of the FEM: residual and banded Jacobian in one pass.

The physics is that of forces.py (which stays as the readable numpy reference, and the tests
check the two against each other): per element, tension-only axial stiffness with a C1
slack blend, axial damping, geometric stiffness, Morison drag and added mass on each half
(with lagged directions ``th`` at each element end); per node, weight, seabed spring-damper (C1 blend, lagged
damper engagement), regularized seabed friction, point drag, Rayleigh mass damping.

numba is used because a step of the two-line deck must take well under a millisecond and
numpy's per-call overhead alone was several times that (README, benchmarks).
"""
from __future__ import annotations

import numpy as np
from numba import njit, types
from numba.extending import intrinsic

DIAG = 10  # LAPACK banded storage, kl = ku = 5: main diagonal row 2*5


@njit(cache=True)
def _add_block(ab, k1, k2, blk, scale):
    """ab += scale * blk at block (k1, k2) of the free-DOF matrix."""
    for r in range(3):
        for c in range(3):
            row = 3 * k1 + r
            col = 3 * k2 + c
            ab[DIAG + row - col, col] += scale * blk[r, c]


@njit(cache=True)
def _soft_ramp(x, e0):
    """max(x, 0) with a C1 blend over +-e0: (value, slope), as forces.soft_ramp."""
    if x > e0:
        return x, 1.0
    if x < -e0:
        return 0.0, 0.0
    return (x + e0) ** 2 / (4 * e0), (x + e0) / (2 * e0)


@njit(cache=True)
def residual_jacobian(X, V, A, th, engage, U, a, b, L0, EA, BA, kdn, kdt, madd_n, madd_t,
                      node_weight, contact_area, mass_iso, node_cda, dof_node, broken,
                      depth, rho, kbot, cbot, mu, vfric, ray_m, slack_strain, seabed_blend,
                      want_jac, cK, cC, cM, F, T, R, ab):
    """F (nn,3): net force on nodes (no inertia); T (ne,): tensions; R (nfree,3): the
    residual M A - F on the free nodes; ab: cK K + cC C + cM M in banded storage."""
    nn = X.shape[0]
    ne = a.shape[0]
    for n in range(nn):
        for j in range(3):
            F[n, j] = node_weight[n, j]
    if want_jac:
        ab[:, :] = 0.0
    blk = np.empty((3, 3))
    tt = np.empty((3, 3))
    tth = np.empty((3, 3))
    for e in range(ne):
        ia = a[e]
        ib = b[e]
        dx0 = X[ib, 0] - X[ia, 0]
        dx1 = X[ib, 1] - X[ia, 1]
        dx2 = X[ib, 2] - X[ia, 2]
        length = np.sqrt(dx0 * dx0 + dx1 * dx1 + dx2 * dx2)
        t0 = dx0 / length
        t1 = dx1 / length
        t2 = dx2 / length
        ldot = (V[ib, 0] - V[ia, 0]) * t0 + (V[ib, 1] - V[ia, 1]) * t1 + (V[ib, 2] - V[ia, 2]) * t2
        strain = length / L0[e] - 1.0
        ea = 0.0 if broken[e] else EA[e]
        ba = 0.0 if broken[e] else BA[e]
        elastic, slope = _soft_ramp(strain, slack_strain)
        ten = ea * elastic + ba * ldot / L0[e]
        T[e] = ten
        F[ia, 0] += ten * t0
        F[ia, 1] += ten * t1
        F[ia, 2] += ten * t2
        F[ib, 0] -= ten * t0
        F[ib, 1] -= ten * t1
        F[ib, 2] -= ten * t2
        for end in range(2):
            node = ia if end == 0 else ib
            h0 = th[e, end, 0]
            h1 = th[e, end, 1]
            h2 = th[e, end, 2]
            vr0 = U[node, 0] - V[node, 0]
            vr1 = U[node, 1] - V[node, 1]
            vr2 = U[node, 2] - V[node, 2]
            vt = vr0 * h0 + vr1 * h1 + vr2 * h2
            vn0 = vr0 - vt * h0
            vn1 = vr1 - vt * h1
            vn2 = vr2 - vt * h2
            vn = np.sqrt(vn0 * vn0 + vn1 * vn1 + vn2 * vn2)
            cn = kdn[e] * vn
            ct = kdt[e] * abs(vt)
            F[node, 0] += cn * vn0 + ct * vt * h0
            F[node, 1] += cn * vn1 + ct * vt * h1
            F[node, 2] += cn * vn2 + ct * vt * h2
            k = dof_node[node]
            if k >= 0:
                # inertia of the added mass, in the residual
                acc0 = A[node, 0]
                acc1 = A[node, 1]
                acc2 = A[node, 2]
                at = acc0 * h0 + acc1 * h1 + acc2 * h2
                R[k, 0] += madd_n[e] * (acc0 - at * h0) + madd_t[e] * at * h0
                R[k, 1] += madd_n[e] * (acc1 - at * h1) + madd_t[e] * at * h1
                R[k, 2] += madd_n[e] * (acc2 - at * h2) + madd_t[e] * at * h2
                if want_jac:
                    hv = (h0, h1, h2)
                    for r in range(3):
                        for c in range(3):
                            tth[r, c] = hv[r] * hv[c]
                    vnv = (vn0, vn1, vn2)
                    inv = kdn[e] / vn if vn > 1e-9 else 0.0
                    for r in range(3):
                        for c in range(3):
                            eye = 1.0 if r == c else 0.0
                            cd = cn * (eye - tth[r, c]) + inv * vnv[r] * vnv[c] \
                                + 2.0 * ct * tth[r, c]
                            ma = madd_n[e] * (eye - tth[r, c]) + madd_t[e] * tth[r, c]
                            blk[r, c] = cC * cd + cM * ma
                    _add_block(ab, k, k, blk, 1.0)
        if want_jac:
            tv = (t0, t1, t2)
            eal = ea * slope / L0[e]
            geo = max(ten, 0.0) / length
            cax = ba / L0[e]
            for r in range(3):
                for c in range(3):
                    eye = 1.0 if r == c else 0.0
                    tt[r, c] = tv[r] * tv[c]
                    blk[r, c] = cK * (eal * tt[r, c] + geo * (eye - tt[r, c])) + cC * cax * tt[r, c]
            ka = dof_node[ia]
            kb = dof_node[ib]
            if ka >= 0:
                _add_block(ab, ka, ka, blk, 1.0)
            if kb >= 0:
                _add_block(ab, kb, kb, blk, 1.0)
            if ka >= 0 and kb >= 0:
                _add_block(ab, ka, kb, blk, -1.0)
                _add_block(ab, kb, ka, blk, -1.0)
    for n in range(nn):
        # seabed
        raw = -depth - X[n, 2]
        p0 = seabed_blend
        if raw > -p0 or engage[n] > 0:
            pen, dpen = _soft_ramp(raw, p0)
            area = contact_area[n]
            fz = (kbot * pen - cbot * engage[n] * V[n, 2]) * area
            F[n, 2] += fz
            cf = 0.0
            if mu > 0 and fz > 0:
                sp = np.sqrt(V[n, 0] ** 2 + V[n, 1] ** 2)
                cf = mu * fz / max(sp, vfric)
                F[n, 0] -= cf * V[n, 0]
                F[n, 1] -= cf * V[n, 1]
            k = dof_node[n]
            if want_jac and k >= 0:
                ab[DIAG, 3 * k + 2] += cK * kbot * area * dpen + cC * cbot * area * engage[n]
                ab[DIAG, 3 * k] += cC * cf
                ab[DIAG, 3 * k + 1] += cC * cf
        if node_cda[n] > 0:
            vr0 = U[n, 0] - V[n, 0]
            vr1 = U[n, 1] - V[n, 1]
            vr2 = U[n, 2] - V[n, 2]
            sp = np.sqrt(vr0 * vr0 + vr1 * vr1 + vr2 * vr2)
            cd = 0.5 * rho * node_cda[n] * sp
            F[n, 0] += cd * vr0
            F[n, 1] += cd * vr1
            F[n, 2] += cd * vr2
        if ray_m > 0:
            for j in range(3):
                F[n, j] -= ray_m * mass_iso[n] * V[n, j]
        k = dof_node[n]
        if k >= 0:
            for j in range(3):
                R[k, j] += mass_iso[n] * A[n, j] - F[n, j]
            if want_jac:
                for j in range(3):
                    ab[DIAG, 3 * k + j] += cM * mass_iso[n] + cC * ray_m * mass_iso[n]


@njit(cache=True)
def lagged_state(X, frm, to, depth, seabed_blend, th, engage):
    """Drag and added-mass directions at each element end (th (ne, 2, 3): the unit vector
    X[to] - X[frm], model.hydro_direction_ends) and seabed damper engagement at the start of
    a step."""
    for e in range(frm.shape[0]):
        for k in range(2):
            if k == 1 and frm[e, 1] == frm[e, 0] and to[e, 1] == to[e, 0]:
                # the element's own direction at both ends (the "element" convention, the
                # ends of a line): computed once
                th[e, 1, 0] = th[e, 0, 0]
                th[e, 1, 1] = th[e, 0, 1]
                th[e, 1, 2] = th[e, 0, 2]
                continue
            d0 = X[to[e, k], 0] - X[frm[e, k], 0]
            d1 = X[to[e, k], 1] - X[frm[e, k], 1]
            d2 = X[to[e, k], 2] - X[frm[e, k], 2]
            inv = 1.0 / np.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
            th[e, k, 0] = d0 * inv
            th[e, k, 1] = d1 * inv
            th[e, k, 2] = d2 * inv
    p0 = seabed_blend
    for n in range(X.shape[0]):
        raw = -depth - X[n, 2]
        if raw > p0:
            engage[n] = 1.0
        elif raw < -p0:
            engage[n] = 0.0
        else:
            engage[n] = (raw + p0) / (2 * p0)



# ---------------------------------------------------------------------------- one Newmark step
# The whole Newton iteration of a Newmark step in one compiled call (issue 22: numpy's and
# scipy's per-call overheads were most of a two-line step). Each expression is the one the
# numpy code had, term by term and in its order (no fastmath: no reassociation). The banded LU
# and solve (band_factor, band_solve: the statics' solve, rthmt_mj/fem/banded.py) are LAPACK's
# dgbtf2/dgbtrs operation for operation, with the fused multiply-adds OpenBLAS's kernels use;
# the Newmark step's matrix, symmetric positive definite, is factored by band_cholesky
# (dpbtf2's order). tests/test_fem_kernel.py holds both to scipy's LAPACK to round-off.

@intrinsic
def _fma(typingctx, x, y, z):
    """x * y + z rounded once (LLVM's llvm.fma)."""
    sig = types.float64(types.float64, types.float64, types.float64)

    def codegen(context, builder, signature, args):
        return builder.fma(*args)
    return sig, codegen


@njit(cache=True)
def band_factor(ab, kl, ku, piv):
    """LU with partial pivoting of a band matrix in LAPACK's storage (2 kl + ku + 1 rows,
    in place), as dgbtf2; ``piv`` 0-based. Returns 0, or j + 1 at the first zero pivot j."""
    n = ab.shape[1]
    kv = ku + kl
    for j in range(ku + 1, min(kv, n)):
        for i in range(kv - j, kl):
            ab[i, j] = 0.0
    ju = 0
    for j in range(n):
        if j + kv < n:
            for i in range(kl):
                ab[i, j + kv] = 0.0
        km = min(kl, n - 1 - j)
        jp = 0
        best = abs(ab[kv, j])
        for i in range(1, km + 1):
            if abs(ab[kv + i, j]) > best:
                best = abs(ab[kv + i, j])
                jp = i
        piv[j] = jp + j
        if ab[kv + jp, j] == 0.0:
            return j + 1
        ju = max(ju, min(j + ku + jp, n - 1))
        if jp != 0:
            for c in range(ju - j + 1):
                t = ab[kv + jp - c, j + c]
                ab[kv + jp - c, j + c] = ab[kv - c, j + c]
                ab[kv - c, j + c] = t
        if km > 0:
            r = 1.0 / ab[kv, j]
            for i in range(1, km + 1):
                ab[kv + i, j] *= r
            for c in range(1, ju - j + 1):
                f = -ab[kv - c, j + c]
                for i in range(1, km + 1):
                    ab[kv - c + i, j + c] = _fma(f, ab[kv + i, j], ab[kv - c + i, j + c])
    return 0


@njit(cache=True)
def band_solve(ab, kl, ku, piv, b):
    """b <- A^-1 b with band_factor's LU (dgbtrs, no transpose: dger then dtbsv)."""
    n = ab.shape[1]
    kd = ku + kl
    for j in range(n - 1):
        lm = min(kl, n - 1 - j)
        p = piv[j]
        if p != j:
            t = b[p]
            b[p] = b[j]
            b[j] = t
        f = -b[j]
        for i in range(1, lm + 1):
            b[j + i] = _fma(f, ab[kd + i, j], b[j + i])
    k = kl + ku
    for j in range(n - 1, -1, -1):
        b[j] = b[j] / ab[kd, j]
        f = -b[j]
        for i in range(max(0, j - k), j):
            b[i] = _fma(f, ab[kd + i - j, j], b[i])


@njit(cache=True)
def band_cholesky(ab, kd, dinv):
    """Cholesky L L^T of a symmetric positive definite band matrix, in place on the lower band
    of ``ab`` in band_factor's storage (A[i, j], i >= j, at ab[2 kd + i - j, j]; the rows above
    are not read), as LAPACK's dpbtf2 (lower); ``dinv`` gets 1 / L[j, j] (the solve multiplies
    instead of dividing). Returns 0, or j + 1 at the first pivot that is not positive (the
    matrix is not positive definite, or not finite).

    The Newmark step's matrix cK K + cC C + cM M is symmetric positive definite: the element
    stiffness (elastic and geometric, tension >= 0), the drag, seabed and friction damping
    blocks are symmetric positive semi-definite and the mass (structural and added) positive
    definite (tests/test_fem_kernel.py checks it); the LU with pivoting (band_factor) does
    three times the work (issue 33)."""
    n = ab.shape[1]
    d = 2 * kd
    first = 0
    if kd == 5:
        # away from the end, the band's five rows written out (the general loop below, unrolled)
        for j in range(n - 5):
            ajj = ab[10, j]
            if not ajj > 0.0:
                return j + 1
            ajj = np.sqrt(ajj)
            ab[10, j] = ajj
            r = 1.0 / ajj
            dinv[j] = r
            l1 = ab[11, j] * r
            l2 = ab[12, j] * r
            l3 = ab[13, j] * r
            l4 = ab[14, j] * r
            l5 = ab[15, j] * r
            ab[11, j], ab[12, j], ab[13, j], ab[14, j], ab[15, j] = l1, l2, l3, l4, l5
            ab[10, j + 1] -= l1 * l1
            ab[11, j + 1] -= l2 * l1
            ab[12, j + 1] -= l3 * l1
            ab[13, j + 1] -= l4 * l1
            ab[14, j + 1] -= l5 * l1
            ab[10, j + 2] -= l2 * l2
            ab[11, j + 2] -= l3 * l2
            ab[12, j + 2] -= l4 * l2
            ab[13, j + 2] -= l5 * l2
            ab[10, j + 3] -= l3 * l3
            ab[11, j + 3] -= l4 * l3
            ab[12, j + 3] -= l5 * l3
            ab[10, j + 4] -= l4 * l4
            ab[11, j + 4] -= l5 * l4
            ab[10, j + 5] -= l5 * l5
        first = max(n - 5, 0)
    for j in range(first, n):
        ajj = ab[d, j]
        if not ajj > 0.0:
            return j + 1
        ajj = np.sqrt(ajj)
        ab[d, j] = ajj
        r = 1.0 / ajj
        dinv[j] = r
        kn = min(kd, n - 1 - j)
        for i in range(1, kn + 1):
            ab[d + i, j] *= r
        for c in range(1, kn + 1):
            f = ab[d + c, j]
            col = j + c
            for i in range(c, kn + 1):
                ab[d + i - c, col] -= ab[d + i, j] * f
    return 0


@njit(cache=True)
def _cholesky_solve_rows(ab, kd, dinv, b, lo, hi, forward):
    """Rows lo..hi-1 of band_cholesky_solve's forward (L y = b) or back (L^T x = y) pass, for
    any kd (the ends of the band)."""
    n = ab.shape[1]
    d = 2 * kd
    if forward:
        for j in range(lo, hi):
            bj = b[j] * dinv[j]
            b[j] = bj
            for i in range(1, min(kd, n - 1 - j) + 1):
                b[j + i] -= ab[d + i, j] * bj
    else:
        for j in range(hi - 1, lo - 1, -1):
            acc = b[j]
            for i in range(min(kd, n - 1 - j), 0, -1):
                acc -= ab[d + i, j] * b[j + i]
            b[j] = acc * dinv[j]


@njit(cache=True)
def band_cholesky_solve(ab, kd, dinv, b):
    """b <- A^-1 b with band_cholesky's factor (dpbtrs, lower: L y = b, then L^T x = y).
    For kd = 5 (the FEM's band) the rows away from the matrix's end run with the five values
    a row needs held in registers, and the back substitution takes x[j + 1], the one just
    found, last: the solve is bound by that chain of dependent operations, not by its
    arithmetic (issue 33)."""
    n = ab.shape[1]
    if kd != 5 or n < 6:
        _cholesky_solve_rows(ab, kd, dinv, b, 0, n, True)
        _cholesky_solve_rows(ab, kd, dinv, b, 0, n, False)
        return
    p0, p1, p2, p3, p4 = b[0], b[1], b[2], b[3], b[4]
    for j in range(n - 5):
        y = p0 * dinv[j]
        b[j] = y
        p0 = p1 - ab[11, j] * y
        p1 = p2 - ab[12, j] * y
        p2 = p3 - ab[13, j] * y
        p3 = p4 - ab[14, j] * y
        p4 = b[j + 5] - ab[15, j] * y
    b[n - 5], b[n - 4], b[n - 3], b[n - 2], b[n - 1] = p0, p1, p2, p3, p4
    _cholesky_solve_rows(ab, kd, dinv, b, n - 5, n, True)
    _cholesky_solve_rows(ab, kd, dinv, b, n - 5, n, False)
    q1, q2, q3, q4, q5 = b[n - 5], b[n - 4], b[n - 3], b[n - 2], b[n - 1]
    for j in range(n - 6, -1, -1):
        x = ((((b[j] - ab[15, j] * q5) - ab[14, j] * q4) - ab[13, j] * q3)
             - ab[12, j] * q2) - ab[11, j] * q1
        x *= dinv[j]
        b[j] = x
        q5, q4, q3, q2, q1 = q4, q3, q2, q1, x


@njit(cache=True)
def newmark_newton(X, V, A, free, dt, beta, gamma, tolerance, velocity_tolerance,
                   max_iterations, th, engage, U, a, b, L0, EA, BA, kdn, kdt, madd_n, madd_t,
                   node_weight, contact_area, mass_iso, node_cda, dof_node, broken, depth, rho,
                   kbot, cbot, mu, vfric, ray_m, slack_strain, seabed_blend, F, T, R, ab,
                   dinv, rhs, Xn, Vn, An, Xf, reuse):
    """Newton iterations of one Newmark (beta, gamma) step of ``dt`` from the state in X, V,
    A (the coupled nodes already moved), predictor constant acceleration; modified Newton
    (the Jacobian factored on the first iteration and every fourth; with ``reuse``, ab and
    dinv already hold a previous step's factorization of the same step size, used until the
    fourth iteration or until it converges slowly: issue 22, the factorization and the
    Jacobian were 60 % of a step).
    Leaves the accepted
    iterate in X, V, A and its forces in F, T. Returns (status, iterations, last
    correction): status 1 converged, 0 not (or non-finite), -j a pivot at j that is not
    positive (band_cholesky: the matrix is symmetric positive definite by construction)."""
    c0 = 1.0 / (beta * dt * dt)
    cg = gamma / (beta * dt)
    bdt = beta * dt
    ka = 0.5 / beta - 1.0
    g1 = 1.0 - gamma
    h = 0.5 * dt * dt
    nf = free.shape[0]
    for i in range(nf):
        n = free[i]
        for j in range(3):
            Xn[i, j] = X[n, j]
            Vn[i, j] = V[n, j]
            An[i, j] = A[n, j]
            Xf[i, j] = (Xn[i, j] + dt * Vn[i, j]) + h * An[i, j]
    factored = reuse
    stale = reuse  # the factorization is a previous step's
    step_size = np.inf
    previous = np.inf
    for k in range(max_iterations):
        for i in range(nf):
            n = free[i]
            for j in range(3):
                af = (c0 * (Xf[i, j] - Xn[i, j]) - Vn[i, j] / bdt) - ka * An[i, j]
                X[n, j] = Xf[i, j]
                V[n, j] = Vn[i, j] + dt * (g1 * An[i, j] + gamma * af)
                A[n, j] = af
                R[i, j] = 0.0
        # a previous step's factorization is refreshed as soon as it converges slowly (the
        # correction shrinking less than 4x an iteration)
        refresh = (not factored) or k % 4 == 3 or (stale and step_size > 0.25 * previous)
        residual_jacobian(X, V, A, th, engage, U, a, b, L0, EA, BA, kdn, kdt, madd_n, madd_t,
                          node_weight, contact_area, mass_iso, node_cda, dof_node, broken,
                          depth, rho, kbot, cbot, mu, vfric, ray_m, slack_strain,
                          seabed_blend, refresh, 1.0, cg, c0, F, T, R, ab)
        if refresh:
            info = band_cholesky(ab, 5, dinv)
            if info != 0:
                return -info, k + 1, step_size
            factored = True
            stale = False
        m = 0
        for i in range(nf):
            for j in range(3):
                rhs[m] = -R[i, j]
                m += 1
        band_cholesky_solve(ab, 5, dinv, rhs)
        previous = step_size
        step_size = 0.0
        for m in range(rhs.shape[0]):
            v = abs(rhs[m])
            if v > step_size or v != v:
                step_size = v
                if v != v:
                    break
        if not np.isfinite(step_size):
            return 0, k + 1, step_size
        if step_size < tolerance and step_size * cg < velocity_tolerance:
            return 1, k + 1, step_size
        scale = 0.5 if k >= 8 else 1.0  # slow convergence: damp the correction
        m = 0
        for i in range(nf):
            for j in range(3):
                Xf[i, j] = Xf[i, j] + (rhs[m] * scale if scale != 1.0 else rhs[m])
                m += 1
    return 0, max_iterations, step_size


@njit(cache=True)
def gather_coupled(F, nodes, elements, point, broken, out):
    """out[point[i]] += F[nodes[i]] for every line end whose end element is not broken, in
    order (the coupled points' forces)."""
    for i in range(nodes.shape[0]):
        if not broken[elements[i]]:
            for j in range(3):
                out[point[i], j] += F[nodes[i], j]


@njit(cache=True)
def move_coupled(X, V, x, v, dt, nodes, point):
    """The coupled nodes at the end of a step: X[nodes[i]] = x + v dt, V[nodes[i]] = v of their
    point (x, v flat, 3 per point), as MooringSystem._set_coupled(x + v dt, v)."""
    for i in range(nodes.shape[0]):
        n = nodes[i]
        p = 3 * point[i]
        for j in range(3):
            X[n, j] = x[p + j] + v[p + j] * dt
            V[n, j] = v[p + j]
