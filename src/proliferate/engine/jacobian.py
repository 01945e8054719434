"""The contact-force Jacobian dF/dq of a state, as a sparse matrix, for the implicit
integrator's Newton steps.

Each touching pair contributes four 3x3 blocks (forces and torques of both particles
against the pose (x, y, theta) of either), from forward differences of the pair kernel
itself: four extra kernel calls per touching pair (the pose of i nudged along x, y and
theta, of j along theta; a pair depends on the two positions only through r_j - r_i, so
the derivatives along j's position are minus those along i's), each pair written to its
own rows (bit-identical for any thread count).  Side walls add a diagonal block per particle.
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
                        if side == 1 and dof < 2:
                            # the pair's forces and torques depend on r_j - r_i only:
                            # d/dr_j = -d/dr_i, no kernel call
                            for c4 in range(4):
                                out[q, 1, dof, c4] = -out[q, 0, dof, c4]
                            continue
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
def _difference_blocks(n, m, grid, x, y, th, w):
    """The forward-difference blocks of every touching pair and wall contact at the state
    (``w`` must hold its bodies): (first, pj, pair blocks, pair kinds, wall blocks,
    touches a wall), shared by the Jacobian, the step system and the Hessian."""
    x0, y0, cell, nx, ny = grid.x0, grid.y0, grid.cell, grid.nx, grid.ny
    if grid.grows and n > 0:
        x0, y0, cell, nx, ny = grid_around(n, x, y, grid.cell)
    first, pj, pdx = candidate_pairs(n, x, y, w.rb, x0, y0, cell, nx, ny, grid.period)
    h_pos = 1e-7 * m.width
    h_ang = 1e-7
    blocks, kind = _pair_blocks(n, m.shape, m.rc, m.stiffness, m.smoothing, x, y, th, w.c, w.s, w.hx, w.hy,
                                first, pj, pdx, h_pos, h_ang)
    wall_blocks, has_wall = _wall_blocks(n, m, x, y, th, w.hx, w.hy, h_pos, h_ang)
    return first, pj, blocks, kind, wall_blocks, has_wall


@jit(calls_parallel=True)
def force_jacobian(n, m, grid, x, y, th, w):
    """COO triplets of dF/dq at the state (``w`` must hold its bodies: particle_bodies
    of the same state)."""
    first, pj, blocks, kind, wall_blocks, has_wall = _difference_blocks(n, m, grid, x, y, th, w)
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
def _block_pattern(n, first, pj, kind):
    """Block-CSR pattern of J over the touching pairs: each particle's own block and one
    per partner, sorted by column (duplicates merged).  Returns (bptr, bcol, the block
    of each particle's diagonal, of each pair's (i, j) and of its (j, i))."""
    npairs = first[n]
    count = np.ones(n + 1, dtype=np.int64)
    count[n] = 0
    for i in range(n):
        for q in range(first[i], first[i + 1]):
            if kind[q] != PAIR_NONE:
                count[i] += 1
                count[pj[q]] += 1
    start = np.zeros(n + 1, dtype=np.int64)
    for i in range(n):
        start[i + 1] = start[i] + count[i]
    col = np.empty(start[n], dtype=np.int64)
    fill = start[:n].copy()
    entry_ij = np.full(npairs, -1, dtype=np.int64)
    entry_ji = np.full(npairs, -1, dtype=np.int64)
    for i in range(n):
        col[fill[i]] = i
        fill[i] += 1
    for i in range(n):
        for q in range(first[i], first[i + 1]):
            if kind[q] != PAIR_NONE:
                j = pj[q]
                col[fill[i]] = j
                entry_ij[q] = fill[i]
                fill[i] += 1
                col[fill[j]] = i
                entry_ji[q] = fill[j]
                fill[j] += 1
    block_of = np.empty(start[n], dtype=np.int64)
    bptr = np.zeros(n + 1, dtype=np.int64)
    bcol = np.empty(start[n], dtype=np.int64)
    nb = 0
    for i in range(n):
        order = np.argsort(col[start[i]:start[i + 1]], kind="mergesort")
        last = -1
        for t in order:
            e = start[i] + t
            if col[e] != last:
                last = col[e]
                bcol[nb] = last
                nb += 1
            block_of[e] = nb - 1
        bptr[i + 1] = nb
    diag = np.empty(n, dtype=np.int64)
    for i in range(n):
        diag[i] = block_of[start[i]]
    ij = np.full(npairs, -1, dtype=np.int64)
    ji = np.full(npairs, -1, dtype=np.int64)
    for q in range(npairs):
        if entry_ij[q] >= 0:
            ij[q] = block_of[entry_ij[q]]
            ji[q] = block_of[entry_ji[q]]
    return bptr, bcol[:nb].copy(), diag, ij, ji


@jit()
def _assemble_system(n, first, pj, blocks, kind, wall_blocks, has_wall, mob, dt):
    """Block CSR (bptr, bcol, vals) of ``J = I - dt diag(mob) dF/dq`` from the pair and
    wall blocks, summed in a fixed order (pairs in list order, then walls)."""
    bptr, bcol, diag, ij, ji = _block_pattern(n, first, pj, kind)
    vals = np.zeros((bcol.shape[0], 3, 3))
    for i in range(n):
        for a in range(3):
            vals[diag[i], a, a] = 1.0
    for i in range(n):
        for q in range(first[i], first[i + 1]):
            if kind[q] == PAIR_NONE:
                continue
            j = pj[q]
            for side in range(2):
                # the blocks of rows i and j in the column of particle i (side 0) or j
                bi = diag[i] if side == 0 else ij[q]
                bj = ji[q] if side == 0 else diag[j]
                for dof in range(3):
                    d = blocks[q, side, dof]
                    # F_i = (fx, fy, tau_i); F_j = (-fx, -fy, tau_j)
                    vals[bi, 0, dof] -= dt * mob[i] * d[0]
                    vals[bi, 1, dof] -= dt * mob[n + i] * d[1]
                    vals[bi, 2, dof] -= dt * mob[2 * n + i] * d[2]
                    vals[bj, 0, dof] += dt * mob[j] * d[0]
                    vals[bj, 1, dof] += dt * mob[n + j] * d[1]
                    vals[bj, 2, dof] -= dt * mob[2 * n + j] * d[3]
    for i in range(n):
        if has_wall[i]:
            for dof in range(3):
                for r in range(3):
                    vals[diag[i], r, dof] -= dt * mob[r * n + i] * wall_blocks[i, dof, r]
    return bptr, bcol, vals


@jit(calls_parallel=True)
def step_system(n, m, grid, x, y, th, w, mob, dt):
    """Block CSR (bptr, bcol, vals) of the implicit step's ``J = I - dt M dF/dq`` at the
    state (``w`` must hold its bodies), from the same pair blocks as ``force_jacobian``."""
    first, pj, blocks, kind, wall_blocks, has_wall = _difference_blocks(n, m, grid, x, y, th, w)
    return _assemble_system(n, first, pj, blocks, kind, wall_blocks, has_wall, mob, dt)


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
    first, pj, blocks, kind, wall_blocks, has_wall = _difference_blocks(n, m, grid, x, y, th, w)
    h_true, h_proj = _pair_hessians(n, first, pj, blocks, kind, w.rb)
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
