"""The implicit steps' linear systems ``J x = b``, ``J = I - dt M dF/dq``: stored in 3x3
blocks, one block row per particle, solved by GMRES with a block ILU(0) preconditioner.

Why blocks: J couples a particle's pose (x, y, theta) only to its own and to its touching
partners', so its 3x3 blocks follow the contact network.  Why ILU(0): the per-particle
block-Jacobi preconditioner of session 12 ignores that network, and on the stiff scenes
GMRES then needed about 33 iterations per solve; the incomplete factorisation on the
network's own pattern keeps the coupling of touching pairs (measured in
docs/speed_accuracy.md, section 6).

Layout (block CSR): block row i holds the blocks of particles ``bcol[bptr[i]:bptr[i+1]]``,
sorted, the diagonal among them; ``vals[p]`` is the block (rows: the components of particle
i, columns: of particle ``bcol[p]``).  Vectors are ordered ``[x_0..x_{n-1}, y_0.., theta_0..]``
as everywhere in the engine.  Every loop is serial in a fixed order, so every result is
the same for any thread count.
"""

import numpy as np

from .._numba import jit


@jit()
def dot(a, b):
    """Serial dot product (the same sum for any thread count)."""
    s = 0.0
    for i in range(a.shape[0]):
        s += a[i] * b[i]
    return s


@jit(inline="always")
def _block_times(B, v0, v1, v2):
    """The 3x3 block B times (v0, v1, v2)."""
    return (B[0, 0] * v0 + B[0, 1] * v1 + B[0, 2] * v2,
            B[1, 0] * v0 + B[1, 1] * v1 + B[1, 2] * v2,
            B[2, 0] * v0 + B[2, 1] * v1 + B[2, 2] * v2)


@jit(inline="always")
def _inverse3(A, out):
    """The inverse of a 3x3 block by its cofactors (a LAPACK call per block costs more
    than the arithmetic); NaN where A is singular, so that a solve with it fails
    visibly instead of raising."""
    c00 = A[1, 1] * A[2, 2] - A[1, 2] * A[2, 1]
    c01 = A[1, 2] * A[2, 0] - A[1, 0] * A[2, 2]
    c02 = A[1, 0] * A[2, 1] - A[1, 1] * A[2, 0]
    det = A[0, 0] * c00 + A[0, 1] * c01 + A[0, 2] * c02
    r = 1.0 / det if det != 0.0 else np.nan
    out[0, 0] = c00 * r
    out[1, 0] = c01 * r
    out[2, 0] = c02 * r
    out[0, 1] = (A[0, 2] * A[2, 1] - A[0, 1] * A[2, 2]) * r
    out[1, 1] = (A[0, 0] * A[2, 2] - A[0, 2] * A[2, 0]) * r
    out[2, 1] = (A[0, 1] * A[2, 0] - A[0, 0] * A[2, 1]) * r
    out[0, 2] = (A[0, 1] * A[1, 2] - A[0, 2] * A[1, 1]) * r
    out[1, 2] = (A[0, 2] * A[1, 0] - A[0, 0] * A[1, 2]) * r
    out[2, 2] = (A[0, 0] * A[1, 1] - A[0, 1] * A[1, 0]) * r


@jit()
def matvec(bptr, bcol, vals, x):
    """J x."""
    n = bptr.shape[0] - 1
    out = np.empty(3 * n)
    for i in range(n):
        s0 = 0.0
        s1 = 0.0
        s2 = 0.0
        for p in range(bptr[i], bptr[i + 1]):
            j = bcol[p]
            a0, a1, a2 = _block_times(vals[p], x[j], x[n + j], x[2 * n + j])
            s0 += a0
            s1 += a1
            s2 += a2
        out[i] = s0
        out[n + i] = s1
        out[2 * n + i] = s2
    return out


@jit()
def diagonal_positions(bptr, bcol):
    """Index of each block row's diagonal block (-1 where a row has none)."""
    n = bptr.shape[0] - 1
    dpos = np.full(n, -1, dtype=np.int64)
    for i in range(n):
        for p in range(bptr[i], bptr[i + 1]):
            if bcol[p] == i:
                dpos[i] = p
    return dpos


@jit()
def ilu0(bptr, bcol, vals):
    """Block ILU(0): ``L U`` equals J on J's block pattern, L unit lower, U upper, both on
    that pattern (no fill).  Returns (the factors in one array of blocks, L's strictly
    below the diagonal and U's on and above it; the inverses of U's diagonal blocks;
    the diagonal positions).  Row by row (the IKJ order), serial."""
    n = bptr.shape[0] - 1
    lu = vals.copy()
    dpos = diagonal_positions(bptr, bcol)
    dinv = np.empty((n, 3, 3))
    where = np.full(n, -1, dtype=np.int64)  # position of column j in the current row
    L = np.empty((3, 3))
    for i in range(n):
        for p in range(bptr[i], bptr[i + 1]):
            where[bcol[p]] = p
        for p in range(bptr[i], dpos[i]):
            k = bcol[p]
            # L_ik = A_ik U_kk^-1, then A_ij -= L_ik U_kj for the j > k in both rows
            for a in range(3):
                for b in range(3):
                    L[a, b] = lu[p, a, 0] * dinv[k, 0, b] + lu[p, a, 1] * dinv[k, 1, b] + lu[p, a, 2] * dinv[k, 2, b]
            lu[p] = L
            for r in range(dpos[k] + 1, bptr[k + 1]):
                s = where[bcol[r]]
                if s >= 0:
                    for a in range(3):
                        for b in range(3):
                            lu[s, a, b] -= L[a, 0] * lu[r, 0, b] + L[a, 1] * lu[r, 1, b] + L[a, 2] * lu[r, 2, b]
        _inverse3(lu[dpos[i]], dinv[i])
        for p in range(bptr[i], bptr[i + 1]):
            where[bcol[p]] = -1
    return lu, dinv, dpos


@jit()
def ilu_solve(bptr, bcol, lu, dinv, dpos, z):
    """``(L U)^{-1} z``: forward substitution with L, backward with U."""
    n = bptr.shape[0] - 1
    y = np.empty(3 * n)
    for i in range(n):
        s0 = z[i]
        s1 = z[n + i]
        s2 = z[2 * n + i]
        for p in range(bptr[i], dpos[i]):
            j = bcol[p]
            a0, a1, a2 = _block_times(lu[p], y[j], y[n + j], y[2 * n + j])
            s0 -= a0
            s1 -= a1
            s2 -= a2
        y[i] = s0
        y[n + i] = s1
        y[2 * n + i] = s2
    x = np.empty(3 * n)
    for i in range(n - 1, -1, -1):
        s0 = y[i]
        s1 = y[n + i]
        s2 = y[2 * n + i]
        for p in range(dpos[i] + 1, bptr[i + 1]):
            j = bcol[p]
            a0, a1, a2 = _block_times(lu[p], x[j], x[n + j], x[2 * n + j])
            s0 -= a0
            s1 -= a1
            s2 -= a2
        x[i], x[n + i], x[2 * n + i] = _block_times(dinv[i], s0, s1, s2)
    return x


@jit()
def gmres(bptr, bcol, vals, lu, dinv, dpos, b, rtol, restart, max_restarts):
    """Restarted GMRES for ``J x = b`` from x = 0, right-preconditioned by the block
    ILU(0) factors (so the residual it bounds is J's own); in place, serial dot
    products.  Returns (x, relative residual |b - J x| / |b|)."""
    size = b.shape[0]
    u = np.zeros(size)  # the preconditioned unknown: x = (LU)^{-1} u
    beta0 = np.sqrt(dot(b, b))
    if beta0 == 0.0:
        return u, 0.0
    r = b.copy()
    rel = 1.0
    V = np.zeros((restart + 1, size))
    H = np.zeros((restart + 1, restart))
    g = np.zeros(restart + 1)  # Givens-rotated right-hand side
    cs = np.zeros(restart)
    sn = np.zeros(restart)
    y = np.zeros(restart)
    for _ in range(max_restarts):
        beta = np.sqrt(dot(r, r))
        if beta == 0.0:  # the last cycle's solution is exact
            rel = 0.0
            break
        H[:, :] = 0.0
        g[:] = 0.0
        for t in range(size):
            V[0, t] = r[t] / beta
        g[0] = beta
        k_used = 0
        for k in range(restart):
            w = matvec(bptr, bcol, vals, ilu_solve(bptr, bcol, lu, dinv, dpos, V[k]))
            for j in range(k + 1):  # modified Gram-Schmidt
                h = dot(w, V[j])
                H[j, k] = h
                for t in range(size):
                    w[t] -= h * V[j, t]
            H[k + 1, k] = np.sqrt(dot(w, w))
            for j in range(k):  # apply the earlier rotations to the new column
                t = cs[j] * H[j, k] + sn[j] * H[j + 1, k]
                H[j + 1, k] = -sn[j] * H[j, k] + cs[j] * H[j + 1, k]
                H[j, k] = t
            den = np.hypot(H[k, k], H[k + 1, k])
            if den == 0.0:
                cs[k], sn[k] = 1.0, 0.0
            else:
                cs[k], sn[k] = H[k, k] / den, H[k + 1, k] / den
            breakdown = H[k + 1, k]
            H[k, k] = cs[k] * H[k, k] + sn[k] * H[k + 1, k]
            H[k + 1, k] = 0.0
            g[k + 1] = -sn[k] * g[k]
            g[k] = cs[k] * g[k]
            k_used = k + 1
            rel = abs(g[k + 1]) / beta0
            if breakdown == 0.0 or rel <= rtol:
                break
            for t in range(size):
                V[k + 1, t] = w[t] / breakdown
        for i in range(k_used - 1, -1, -1):  # back substitution
            s = g[i]
            for j in range(i + 1, k_used):
                s -= H[i, j] * y[j]
            y[i] = s / H[i, i]
        for i in range(k_used):
            for t in range(size):
                u[t] += y[i] * V[i, t]
        if rel <= rtol:
            break
        r = b - matvec(bptr, bcol, vals, ilu_solve(bptr, bcol, lu, dinv, dpos, u))
    return ilu_solve(bptr, bcol, lu, dinv, dpos, u), rel


class StepSystem:
    """One ``J = I - dt M dF/dq`` in blocks with its ILU(0) factors, for solves."""

    def __init__(self, bptr, bcol, vals):
        self.bptr, self.bcol, self.vals = bptr, bcol, vals
        self.lu, self.dinv, self.dpos = ilu0(bptr, bcol, vals)

    def solve(self, b, rtol, max_restarts, restart=40):
        """(x, relative residual) of GMRES(restart) for ``J x = b``."""
        return gmres(self.bptr, self.bcol, self.vals, self.lu, self.dinv, self.dpos, b, rtol, restart, max_restarts)

    def dense(self):
        """J as a dense array (tests and diagnostics)."""
        n = self.bptr.shape[0] - 1
        out = np.zeros((3 * n, 3 * n))
        for i in range(n):
            for p in range(self.bptr[i], self.bptr[i + 1]):
                j = self.bcol[p]
                for a in range(3):
                    for b in range(3):
                        out[a * n + i, b * n + j] += self.vals[p, a, b]
        return out
