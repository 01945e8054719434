"""The contact-force Jacobian dF/dq of a state, as a sparse matrix, for the implicit
integrator's Newton steps.

Each touching pair contributes four 3x3 blocks (forces and torques of both particles
against the pose (x, y, theta) of either), from forward differences of the pair kernel
itself: six extra kernel calls per touching pair, each pair written to its own rows
(bit-identical for any thread count).  Side walls add a diagonal block per particle.
Unknowns are ordered ``[x_0..x_{n-1}, y_0.., theta_0..]``.
"""

import numpy as np
from numba import prange

from .._numba import jit
from ..shapes import PAIR_NONE
from ..shapes import kernels as shape_kernels
from .dynamics import wall_force
from .neighbours import candidate_pairs, grid_around


@jit(inline="always")
def _nudged(dof, h, x, y, c, s, theta):
    """A pose (x, y, cos, sin) moved by h along one degree of freedom."""
    if dof == 0:
        return x + h, y, c, s
    if dof == 1:
        return x, y + h, c, s
    return x, y, np.cos(theta + h), np.sin(theta + h)


@jit(parallel=True)
def _pair_blocks(n, shape, rc, stiffness, centroid, x, y, th, c, s, hx, hy, first, pj, pdx, h_pos, h_ang):
    """Per candidate pair: d(fx, fy, tau_i, tau_j)/d(pose of i, then of j); kind."""
    npairs = first[n]
    out = np.zeros((npairs, 2, 3, 4))
    kind = np.zeros(npairs, dtype=np.int8)
    nchunks = min(n, 256)
    for ch in prange(nchunks):
        roots = np.empty(6)
        entering = np.empty(6, dtype=np.bool_)
        lo = ch * n // nchunks
        hi = (ch + 1) * n // nchunks
        for i in range(lo, hi):
            for q in range(first[i], first[i + 1]):
                j = pj[q]
                xj = x[j] + pdx[q]
                f0x, f0y, t0i, t0j, _cx, _cy, _h, k = shape_kernels.pair(
                    shape, x[i], y[i], c[i], s[i], hx[i], hy[i],
                    xj, y[j], c[j], s[j], hx[j], hy[j], rc, stiffness, centroid, roots, entering,
                )
                kind[q] = k
                if k == PAIR_NONE:
                    continue
                for side in range(2):
                    for dof in range(3):
                        h = h_ang if dof == 2 else h_pos
                        xi_, yi_, ci_, si_ = x[i], y[i], c[i], s[i]
                        xj_, yj_, cj_, sj_ = xj, y[j], c[j], s[j]
                        if side == 0:
                            xi_, yi_, ci_, si_ = _nudged(dof, h, xi_, yi_, ci_, si_, th[i])
                        else:
                            xj_, yj_, cj_, sj_ = _nudged(dof, h, xj_, yj_, cj_, sj_, th[j])
                        fx, fy, ti, tj, _cx, _cy, _h, _k = shape_kernels.pair(
                            shape, xi_, yi_, ci_, si_, hx[i], hy[i],
                            xj_, yj_, cj_, sj_, hx[j], hy[j], rc, stiffness, centroid, roots, entering,
                        )
                        out[q, side, dof, 0] = (fx - f0x) / h
                        out[q, side, dof, 1] = (fy - f0y) / h
                        out[q, side, dof, 2] = (ti - t0i) / h
                        out[q, side, dof, 3] = (tj - t0j) / h
    return out, kind


@jit()
def _assemble(n, first, pj, blocks, kind, wall_blocks, has_wall):
    """COO (rows, cols, values) of dF/dq from the pair and wall blocks."""
    npairs = first[n]
    count = 0
    for q in range(npairs):
        if kind[q] != PAIR_NONE:
            count += 36
    for i in range(n):
        if has_wall[i]:
            count += 9
    rows = np.empty(count, dtype=np.int64)
    cols = np.empty(count, dtype=np.int64)
    vals = np.empty(count)
    m = 0
    for i in range(n):
        for q in range(first[i], first[i + 1]):
            if kind[q] == PAIR_NONE:
                continue
            j = pj[q]
            for side in range(2):
                col_particle = i if side == 0 else j
                for dof in range(3):
                    col = dof * n + col_particle
                    d = blocks[q, side, dof]
                    # F_i = (fx, fy, tau_i); F_j = (-fx, -fy, tau_j)
                    rows[m] = i
                    cols[m] = col
                    vals[m] = d[0]
                    rows[m + 1] = n + i
                    cols[m + 1] = col
                    vals[m + 1] = d[1]
                    rows[m + 2] = 2 * n + i
                    cols[m + 2] = col
                    vals[m + 2] = d[2]
                    rows[m + 3] = j
                    cols[m + 3] = col
                    vals[m + 3] = -d[0]
                    rows[m + 4] = n + j
                    cols[m + 4] = col
                    vals[m + 4] = -d[1]
                    rows[m + 5] = 2 * n + j
                    cols[m + 5] = col
                    vals[m + 5] = d[3]
                    m += 6
    for i in range(n):
        if not has_wall[i]:
            continue
        for dof in range(3):
            for r in range(3):
                rows[m] = r * n + i
                cols[m] = dof * n + i
                vals[m] = wall_blocks[i, dof, r]
                m += 1
    return rows, cols, vals


@jit()
def _wall_blocks(n, m, x, y, th, hx, hy, h_pos, h_ang):
    """d(fx, fy, tau)/d(pose) of the wall force of each particle touching a wall."""
    out = np.zeros((n, 3, 3))
    has = np.zeros(n, dtype=np.bool_)
    if m.wall_x <= 0.0:
        return out, has
    for i in range(n):
        c = np.cos(th[i])
        s = np.sin(th[i])
        f0, t0, _a, _b, h0 = wall_force(m, x[i], y[i], c, s, hx[i], hy[i])
        touched = h0 > 0.0
        for dof in range(3):
            h = h_ang if dof == 2 else h_pos
            xi, yi, ci, si = _nudged(dof, h, x[i], y[i], c, s, th[i])
            f, t, _a, _b, hh = wall_force(m, xi, yi, ci, si, hx[i], hy[i])
            touched = touched or hh > 0.0
            out[i, dof, 0] = (f - f0) / h
            out[i, dof, 2] = (t - t0) / h
        has[i] = touched
    return out, has


@jit(calls_parallel=True)
def force_jacobian(n, m, grid, x, y, th, w):
    """COO triplets of dF/dq at the state (``w`` must hold its bodies: particle_bodies
    of the same state)."""
    x0, y0, cell, nx, ny = grid.x0, grid.y0, grid.cell, grid.nx, grid.ny
    if grid.grows and n > 0:
        x0, y0, cell, nx, ny = grid_around(n, x, y, grid.cell)
    first, pj, pdx = candidate_pairs(n, x, y, w.rb, x0, y0, cell, nx, ny, grid.period)
    h_pos = 1e-7 * m.width
    h_ang = 1e-7
    blocks, kind = _pair_blocks(n, m.shape, m.rc, m.stiffness, m.centroid, x, y, th, w.c, w.s, w.hx, w.hy,
                                first, pj, pdx, h_pos, h_ang)
    wall_blocks, has_wall = _wall_blocks(n, m, x, y, th, w.hx, w.hy, h_pos, h_ang)
    return _assemble(n, first, pj, blocks, kind, wall_blocks, has_wall)


@jit()
def system_matrix(n, rows, cols, vals, mob, dt):
    """CSR of ``J = I - dt diag(mob) K`` (K the COO triplets of dF/dq; duplicates are
    kept, a matrix-vector product sums them in a fixed order) and the inverses of its
    3x3 diagonal blocks (per particle: the block-Jacobi preconditioner)."""
    size = 3 * n
    nnz = vals.shape[0] + size
    counts = np.zeros(size + 1, dtype=np.int64)
    for k in range(vals.shape[0]):
        counts[rows[k] + 1] += 1
    for r in range(size):
        counts[r + 1] += 1  # the identity
    for r in range(size):
        counts[r + 1] += counts[r]
    indptr = counts.copy()
    fill = counts[:-1].copy()
    indices = np.empty(nnz, dtype=np.int64)
    data = np.empty(nnz)
    blocks = np.zeros((n, 3, 3))
    for r in range(size):
        indices[fill[r]] = r
        data[fill[r]] = 1.0
        fill[r] += 1
        blocks[r % n, r // n, r // n] += 1.0
    for k in range(vals.shape[0]):
        r = rows[k]
        v = -dt * mob[r] * vals[k]
        indices[fill[r]] = cols[k]
        data[fill[r]] = v
        fill[r] += 1
        if cols[k] % n == r % n:
            blocks[r % n, r // n, cols[k] // n] += v
    inv = np.empty((n, 3, 3))
    for i in range(n):
        inv[i] = np.linalg.inv(blocks[i])
    return indptr, indices, data, inv


@jit()
def csr_matvec(indptr, indices, data, x):
    out = np.zeros(x.shape[0])
    for r in range(x.shape[0]):
        s = 0.0
        for k in range(indptr[r], indptr[r + 1]):
            s += data[k] * x[indices[k]]
        out[r] = s
    return out


@jit()
def block_solve(inv, x):
    """Apply the block-Jacobi preconditioner (x ordered [x.., y.., theta..])."""
    n = inv.shape[0]
    out = np.empty(3 * n)
    for i in range(n):
        for a in range(3):
            s = 0.0
            for b in range(3):
                s += inv[i, a, b] * x[b * n + i]
            out[a * n + i] = s
    return out
