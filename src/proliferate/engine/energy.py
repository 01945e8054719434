"""Total contact potential of a state and the incremental potential of a backward-Euler
step (issue 10): the function the implicit integrator minimises.

``E(q) = sum_i |r_i - r_i^n|^2 / (2 dt mu_t,i) + (theta_i - theta_i^n)^2 / (2 dt mu_r,i)
+ U(q)``; its gradient is ``(q - q^n) / (dt mu) - F(q)``, i.e. the backward-Euler residual
divided by ``dt mu``.  Pair energies are computed in parallel into their own slots and
summed serially (the same value for any thread count).
"""

import numpy as np
from numba import prange

from .._numba import jit
from ..shapes import kernels as shape_kernels
from .neighbours import candidate_pairs, grid_around


@jit(parallel=True)
def _pair_energies(n, shape, rc, stiffness, x, y, c, s, hx, hy, first, pj, pdx):
    out = np.zeros(first[n])
    nchunks = min(n, 256)
    for ch in prange(nchunks):
        roots = np.empty(6)
        entering = np.empty(6, dtype=np.bool_)
        lo = ch * n // nchunks
        hi = (ch + 1) * n // nchunks
        for i in range(lo, hi):
            for q in range(first[i], first[i + 1]):
                j = pj[q]
                out[q] = shape_kernels.pair_energy(
                    shape, x[i], y[i], c[i], s[i], hx[i], hy[i],
                    x[j] + pdx[q], y[j], c[j], s[j], hx[j], hy[j], rc, stiffness, roots, entering,
                )
    return out


@jit(calls_parallel=True)
def contact_energy(n, m, grid, x, y, w):
    """Contact potential U of the state (``w`` must hold its bodies)."""
    x0, y0, cell, nx, ny = grid.x0, grid.y0, grid.cell, grid.nx, grid.ny
    if grid.grows and n > 0:
        x0, y0, cell, nx, ny = grid_around(n, x, y, grid.cell)
    first, pj, pdx = candidate_pairs(n, x, y, w.rb, x0, y0, cell, nx, ny, grid.period)
    e = _pair_energies(n, m.shape, m.rc, m.stiffness, x, y, w.c, w.s, w.hx, w.hy, first, pj, pdx)
    total = 0.0
    for q in range(e.shape[0]):
        total += e[q]
    if m.wall_x > 0.0:
        for i in range(n):
            for side in (1.0, -1.0):
                total += shape_kernels.wall_energy(m.shape, side, x[i], y[i], w.c[i], w.s[i], w.hx[i], w.hy[i],
                                                   m.rc, m.stiffness, m.wall_x)
    return total


@jit()
def kinetic_term(n, q, qn, mut, mur, dt):
    """The dissipation part of the incremental potential."""
    total = 0.0
    for i in range(n):
        dx = q[i] - qn[i]
        dy = q[n + i] - qn[n + i]
        dth = q[2 * n + i] - qn[2 * n + i]
        total += (dx * dx + dy * dy) / (2.0 * dt * mut[i]) + dth * dth / (2.0 * dt * mur[i])
    return total
