"""Cell lists: candidate pairs in O(N), across the periodic side of the channel.

The grid is fixed for a run (cell size at least the largest interaction range, the sum
of two bounding radii at division).  Each particle ``i`` enumerates the particles
``j > i`` (array order) in its own and the eight neighbouring cells whose bounding
circles overlap; the same routine counts (first pass) and writes (second pass), so the
pair list has no cap and both passes agree by construction.
"""

import numpy as np
from numba import prange

from .._numba import jit


@jit()
def cell_of(x, y, x0, y0, cell, nx, ny):
    ix = int(np.floor((x - x0) / cell))
    iy = int(np.floor((y - y0) / cell))
    ix = min(max(ix, 0), nx - 1)
    iy = min(max(iy, 0), ny - 1)
    return ix, iy


@jit()
def build_cells(n, x, y, x0, y0, cell, nx, ny):
    """Counting sort of particles into cells: (start (nx*ny+1,), items (n,))."""
    ncell = nx * ny
    counts = np.zeros(ncell + 1, dtype=np.int64)
    idx = np.empty(n, dtype=np.int64)
    for i in range(n):
        ix, iy = cell_of(x[i], y[i], x0, y0, cell, nx, ny)
        k = iy * nx + ix
        idx[i] = k
        counts[k + 1] += 1
    for k in range(ncell):
        counts[k + 1] += counts[k]
    fill = counts[:-1].copy()
    items = np.empty(n, dtype=np.int64)
    for i in range(n):  # ascending i within each cell: deterministic order
        k = idx[i]
        items[fill[k]] = i
        fill[k] += 1
    return counts, items


@jit()
def candidates_of(i, x, y, rb, start, items, x0, y0, cell, nx, ny, period, out_j, out_dx, offset, write):
    """Particles j > i whose bounding circles overlap i's; returns their count.

    With ``write`` the partners go to ``out_j[offset:]`` and the x-offset of the
    partner's nearest periodic image to ``out_dx`` (0 without periodicity).
    """
    ix, iy = cell_of(x[i], y[i], x0, y0, cell, nx, ny)
    m = 0
    for ddy in range(-1, 2):
        jy = iy + ddy
        if jy < 0 or jy >= ny:
            continue
        for ddx in range(-1, 2):
            jx = ix + ddx
            if period > 0.0:
                jx = jx % nx
            elif jx < 0 or jx >= nx:
                continue
            k = jy * nx + jx
            for q in range(start[k], start[k + 1]):
                j = items[q]
                if j <= i:
                    continue
                dx = x[j] - x[i]
                shift = 0.0
                if period > 0.0:
                    shift = -period * np.round(dx / period)
                    dx += shift
                dy = y[j] - y[i]
                r = rb[i] + rb[j]
                if dx * dx + dy * dy < r * r:
                    if write:
                        out_j[offset + m] = j
                        out_dx[offset + m] = shift
                    m += 1
    return m


@jit(parallel=True)
def candidate_pairs(n, x, y, rb, x0, y0, cell, nx, ny, period):
    """All candidate pairs: (first (n+1,), partner j, image shift dx), CSR by i."""
    start, items = build_cells(n, x, y, x0, y0, cell, nx, ny)
    counts = np.zeros(n + 1, dtype=np.int64)
    dummy_j = np.empty(0, dtype=np.int64)
    dummy_dx = np.empty(0)
    for i in prange(n):
        counts[i + 1] = candidates_of(i, x, y, rb, start, items, x0, y0, cell, nx, ny, period, dummy_j, dummy_dx, 0, False)
    for i in range(n):
        counts[i + 1] += counts[i]
    pj = np.empty(counts[n], dtype=np.int64)
    pdx = np.empty(counts[n])
    for i in prange(n):
        candidates_of(i, x, y, rb, start, items, x0, y0, cell, nx, ny, period, pj, pdx, counts[i], True)
    return counts, pj, pdx
