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
def _pair_blocks(n, shape, rc, stiffness, smoothing, x, y, th, c, s, hx, hy, first, pj, pdx, h_pos, h_ang):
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
                    xj, y[j], c[j], s[j], hx[j], hy[j], rc, stiffness, smoothing, roots, entering,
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
                            xj_, yj_, cj_, sj_, hx[j], hy[j], rc, stiffness, smoothing, roots, entering,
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
    blocks, kind = _pair_blocks(n, m.shape, m.rc, m.stiffness, m.smoothing, x, y, th, w.c, w.s, w.hx, w.hy,
                                first, pj, pdx, h_pos, h_ang)
    wall_blocks, has_wall = _wall_blocks(n, m, x, y, th, w.hx, w.hy, h_pos, h_ang)
    return _assemble(n, first, pj, blocks, kind, wall_blocks, has_wall)


@jit()
def _csr_with_diagonal(n, rows, cols, vals, diag):
    """CSR of ``diag(diag) + COO(rows, cols, vals)`` (duplicates kept: a matrix-vector
    product sums them in a fixed order, the diagonal first) and its 3x3 per-particle
    diagonal blocks."""
    size = 3 * n
    nnz = vals.shape[0] + size
    counts = np.zeros(size + 1, dtype=np.int64)
    for k in range(vals.shape[0]):
        counts[rows[k] + 1] += 1
    for r in range(size):
        counts[r + 1] += 1
    for r in range(size):
        counts[r + 1] += counts[r]
    indptr = counts.copy()
    fill = counts[:-1].copy()
    indices = np.empty(nnz, dtype=np.int64)
    data = np.empty(nnz)
    blocks = np.zeros((n, 3, 3))
    for r in range(size):
        indices[fill[r]] = r
        data[fill[r]] = diag[r]
        fill[r] += 1
        blocks[r % n, r // n, r // n] += diag[r]
    for k in range(vals.shape[0]):
        r = rows[k]
        indices[fill[r]] = cols[k]
        data[fill[r]] = vals[k]
        fill[r] += 1
        if cols[k] % n == r % n:
            blocks[r % n, r // n, cols[k] // n] += vals[k]
    return indptr, indices, data, blocks


@jit()
def system_matrix(n, rows, cols, vals, mob, dt):
    """CSR of ``J = I - dt diag(mob) K`` (K the COO triplets of dF/dq) and the inverses
    of its 3x3 diagonal blocks (per particle: the block-Jacobi preconditioner)."""
    scaled = np.empty(vals.shape[0])
    for k in range(vals.shape[0]):
        scaled[k] = -dt * mob[rows[k]] * vals[k]
    indptr, indices, data, blocks = _csr_with_diagonal(n, rows, cols, scaled, np.ones(3 * n))
    inv = np.empty((n, 3, 3))
    for i in range(n):
        inv[i] = np.linalg.inv(blocks[i])
    return indptr, indices, data, inv


@jit()
def _spd_block_inverses(n, blocks, mob, dt):
    """Inverses of the 3x3 per-particle blocks, their eigenvalues raised to at least one
    in units where the block's dissipation term is the identity (SPD even where the
    unprojected Hessian is indefinite)."""
    inv = np.empty((n, 3, 3))
    sq = np.empty(3)
    scaled = np.empty((3, 3))
    for i in range(n):
        for a in range(3):
            sq[a] = np.sqrt(dt * mob[a * n + i])
        for a in range(3):
            for b in range(3):
                scaled[a, b] = sq[a] * blocks[i, a, b] * sq[b]
        lam, vec = np.linalg.eigh(scaled)
        for e in range(3):
            if not (lam[e] >= 1.0):
                lam[e] = 1.0
        for a in range(3):
            for b in range(3):
                s = 0.0
                for e in range(3):
                    s += vec[a, e] * vec[b, e] / lam[e]
                inv[i, a, b] = sq[a] * s * sq[b]
    return inv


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


@jit(inline="always")
def _psd_part(Hs, sc, lam, vec, out_true, out_proj):
    """Write the symmetric matrix ``Hs`` (in scaled coordinates, ``sc`` the scales)
    and its positive semidefinite part back in physical coordinates."""
    k = Hs.shape[0]
    for a in range(k):
        for b in range(k):
            out_true[a, b] = Hs[a, b] / (sc[a] * sc[b])
    lam[:], vec[:, :] = np.linalg.eigh(Hs)
    for a in range(k):
        for b in range(a, k):
            v = 0.0
            for e in range(k):
                if lam[e] > 0.0:
                    v += lam[e] * vec[a, e] * vec[b, e]
            v /= sc[a] * sc[b]
            out_proj[a, b] = v
            out_proj[b, a] = v


@jit(parallel=True)
def _pair_hessians(n, first, pj, blocks, kind, rb):
    """Per touching pair, the 6x6 Hessian of its potential, ``-d(F_i, F_j)/d(q_i, q_j)``
    symmetrised (the laws are conservative: the asymmetry is difference error), and its
    projection onto the positive semidefinite cone (negative eigenvalues set to zero,
    as Incremental Potential Contact does: a repulsive contact is concave across its
    normal).  The projection is done with rotations scaled by the bounding radii, so
    that all six coordinates are lengths."""
    npairs = first[n]
    out_true = np.zeros((npairs, 6, 6))
    out_proj = np.zeros((npairs, 6, 6))
    nchunks = min(n, 256)
    for ch in prange(nchunks):
        Hs = np.empty((6, 6))
        sc = np.empty(6)
        lam = np.empty(6)
        vec = np.empty((6, 6))
        lo = ch * n // nchunks
        hi = (ch + 1) * n // nchunks
        for i in range(lo, hi):
            for q in range(first[i], first[i + 1]):
                if kind[q] == PAIR_NONE:
                    continue
                j = pj[q]
                for a in range(6):
                    sc[a] = 1.0
                sc[2] = 1.0 / rb[i]
                sc[5] = 1.0 / rb[j]
                # column (side, dof) -> local side*3 + dof; rows F_i = (fx, fy, tau_i),
                # F_j = (-fx, -fy, tau_j)
                for side in range(2):
                    for dof in range(3):
                        col = side * 3 + dof
                        d = blocks[q, side, dof]
                        Hs[0, col] = -d[0]
                        Hs[1, col] = -d[1]
                        Hs[2, col] = -d[2]
                        Hs[3, col] = d[0]
                        Hs[4, col] = d[1]
                        Hs[5, col] = -d[3]
                for a in range(6):
                    for b in range(a, 6):
                        v = 0.5 * (Hs[a, b] + Hs[b, a]) * sc[a] * sc[b]
                        Hs[a, b] = v
                        Hs[b, a] = v
                _psd_part(Hs, sc, lam, vec, out_true[q], out_proj[q])
    return out_true, out_proj


@jit()
def _wall_hessians(n, wall_blocks, has_wall, rb):
    """The same for each particle's wall contact (3x3)."""
    out_true = np.zeros((n, 3, 3))
    out_proj = np.zeros((n, 3, 3))
    Hs = np.empty((3, 3))
    sc = np.empty(3)
    lam = np.empty(3)
    vec = np.empty((3, 3))
    for i in range(n):
        if not has_wall[i]:
            continue
        sc[0] = 1.0
        sc[1] = 1.0
        sc[2] = 1.0 / rb[i]
        for a in range(3):
            for b in range(3):
                Hs[a, b] = -0.5 * (wall_blocks[i, b, a] + wall_blocks[i, a, b]) * sc[a] * sc[b]
        _psd_part(Hs, sc, lam, vec, out_true[i], out_proj[i])
    return out_true, out_proj


@jit()
def _assemble_hessian(n, first, pj, h_true, h_proj, kind, w_true, w_proj, has_wall):
    """COO (rows, cols, true values, projected values) of the contact potential's Hessian."""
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
    vt = np.empty(count)
    vp = np.empty(count)
    m = 0
    for i in range(n):
        for q in range(first[i], first[i + 1]):
            if kind[q] == PAIR_NONE:
                continue
            j = pj[q]
            for a in range(6):
                ra = (a % 3) * n + (i if a < 3 else j)
                for b in range(6):
                    rows[m] = ra
                    cols[m] = (b % 3) * n + (i if b < 3 else j)
                    vt[m] = h_true[q, a, b]
                    vp[m] = h_proj[q, a, b]
                    m += 1
    for i in range(n):
        if not has_wall[i]:
            continue
        for a in range(3):
            for b in range(3):
                rows[m] = a * n + i
                cols[m] = b * n + i
                vt[m] = w_true[i, a, b]
                vp[m] = w_proj[i, a, b]
                m += 1
    return rows, cols, vt, vp


@jit(calls_parallel=True)
def potential_hessian(n, m, grid, x, y, th, w):
    """COO triplets of the contact potential's Hessian: (rows, cols, values, values
    projected pair by pair onto the positive semidefinite cone); ``w`` must hold the
    state's bodies."""
    x0, y0, cell, nx, ny = grid.x0, grid.y0, grid.cell, grid.nx, grid.ny
    if grid.grows and n > 0:
        x0, y0, cell, nx, ny = grid_around(n, x, y, grid.cell)
    first, pj, pdx = candidate_pairs(n, x, y, w.rb, x0, y0, cell, nx, ny, grid.period)
    h_pos = 1e-7 * m.width
    h_ang = 1e-7
    blocks, kind = _pair_blocks(n, m.shape, m.rc, m.stiffness, m.smoothing, x, y, th, w.c, w.s, w.hx, w.hy,
                                first, pj, pdx, h_pos, h_ang)
    h_true, h_proj = _pair_hessians(n, first, pj, blocks, kind, w.rb)
    wall_blocks, has_wall = _wall_blocks(n, m, x, y, th, w.hx, w.hy, h_pos, h_ang)
    w_true, w_proj = _wall_hessians(n, wall_blocks, has_wall, w.rb)
    return _assemble_hessian(n, first, pj, h_true, h_proj, kind, w_true, w_proj, has_wall)


@jit()
def hessian_matrix(n, rows, cols, vals, mob, dt):
    """CSR of the incremental potential's Hessian ``H = diag(1/(dt mob)) + H_U`` (H_U
    symmetric COO triplets from ``potential_hessian``) and its SPD block-Jacobi
    preconditioner (``_spd_block_inverses``)."""
    diag = np.empty(3 * n)
    for r in range(3 * n):
        diag[r] = 1.0 / (dt * mob[r])
    indptr, indices, data, blocks = _csr_with_diagonal(n, rows, cols, vals, diag)
    return indptr, indices, data, _spd_block_inverses(n, blocks, mob, dt)
