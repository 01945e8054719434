"""Cell lists: candidate pairs in O(N), across the periodic side of the channel.

The grid is fixed for a run (cell size at least the largest interaction range, the sum
of two bounding radii at division).  Each particle ``i`` enumerates the particles after
it in its own cell and all particles in four of its eight neighbour cells (a half
stencil: every pair of particles is met exactly once), keeping those whose bounding
circles overlap.  The order is fixed by the cell sort, so the pair list -- and every
result -- is the same for any thread count.
"""

import numpy as np
from numba import prange

from .._numba import jit
from ..domains.kernels import wrap_x


def point_grid(x, y, cell, period_x=None):
    """Cell grid covering a point set (for analysis, outside a run's fixed grid).

    Returns ``(x, x0, y0, cell, nx, ny, period)`` with ``x`` wrapped into one period
    when ``period_x`` is given (cells then tile the period exactly and are at least
    ``cell`` wide); ``nx < 3`` means the period is too short for the stencil.
    """
    x = np.ascontiguousarray(x, dtype=np.float64)
    y = np.ascontiguousarray(y, dtype=np.float64)
    if period_x:
        x = wrap_x(x, float(period_x))
        nx = int(np.floor(period_x / cell))
        cell, x0, period = (period_x / nx if nx else period_x), -period_x / 2, float(period_x)
    else:
        x0, period = x.min() - 1e-9, 0.0
        nx = int(np.ceil((x.max() - x0) / cell)) + 1
    y0 = y.min() - 1e-9
    ny = int(np.ceil((y.max() - y0) / cell)) + 1
    return x, x0, y0, cell, nx, ny, period


@jit()
def grid_around(n, x, y, cell):
    """(x0, y0, cell, nx, ny) of a grid covering the particles, for domains whose grid
    follows the colony (``Grid.grows``).  Cells are at least ``cell`` wide, and wider
    where a stray particle would otherwise make the grid much larger than the colony
    (at most about 4n + 64 cells).  A NaN position is skipped by min/max (the step then
    stops on it as non-finite); an infinite extent gets one cell."""
    xmin = x[0]
    xmax = x[0]
    ymin = y[0]
    ymax = y[0]
    for i in range(1, n):
        xmin = min(xmin, x[i])
        xmax = max(xmax, x[i])
        ymin = min(ymin, y[i])
        ymax = max(ymax, y[i])
    span_x = xmax - xmin + cell
    span_y = ymax - ymin + cell
    if not (np.isfinite(span_x) and np.isfinite(span_y)):
        return 0.0, 0.0, 1.0, 1, 1
    most = 4.0 * n + 64.0
    if span_x * span_y > most * cell * cell:
        cell = np.sqrt(span_x * span_y / most)
    x0 = xmin - 0.5 * cell
    y0 = ymin - 0.5 * cell
    return x0, y0, cell, int((xmax - x0) / cell) + 1, int((ymax - y0) / cell) + 1


@jit()
def cell_of(x, y, x0, y0, cell, nx, ny):
    ix = int(np.floor((x - x0) / cell))
    iy = int(np.floor((y - y0) / cell))
    ix = min(max(ix, 0), nx - 1)
    iy = min(max(iy, 0), ny - 1)
    return ix, iy


@jit()
def build_cells(n, x, y, x0, y0, cell, nx, ny):
    """Counting sort of particles into cells.

    Returns ``start`` (nx*ny+1,), ``items`` (n,: particles grouped by cell, ascending
    within a cell), ``slot`` (n,: each particle's position in ``items``) and ``idx``
    (n,: each particle's cell).
    """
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
    slot = np.empty(n, dtype=np.int64)
    for i in range(n):  # ascending i within each cell: deterministic order
        k = idx[i]
        items[fill[k]] = i
        slot[i] = fill[k]
        fill[k] += 1
    return counts, items, slot, idx


# Half stencil: the own cell (forward in cell order) and four neighbours, so that every
# pair of cells is visited once.
_STENCIL_X = (1, -1, 0, 1)
_STENCIL_Y = (0, 1, 1, 1)


@jit(inline="always")
def nearest_image_overlap(xi, yi, ri, xj, yj, rj, period):
    """(bounding circles overlap, x-offset of j's nearest periodic image) of a pair;
    positions are wrapped into one period, ``period = 0`` for none."""
    dx = xj - xi
    shift = 0.0
    if period > 0.0:
        if dx > 0.5 * period:
            shift = -period
        elif dx < -0.5 * period:
            shift = period
        dx += shift
    dy = yj - yi
    r = ri + rj
    return dx * dx + dy * dy < r * r, shift


@jit(parallel=True)
def candidate_pairs(n, x, y, rb, x0, y0, cell, nx, ny, period):
    """All candidate pairs: (first (n+1,), partner j, image shift dx), CSR by i.

    One pass into rows of a guessed width; a row that overflows widens all rows and the
    pass is repeated, so there is no cap on partners per particle.
    """
    start, items, slot, idx = build_cells(n, x, y, x0, y0, cell, nx, ny)
    counts = np.zeros(n, dtype=np.int64)
    width = 16
    while True:
        rows_j = np.empty((n, width), dtype=np.int64)
        rows_dx = np.empty((n, width))
        # Each i's partners in its half stencil, written out here rather than called: a
        # call per particle that takes arrays increfs and decrefs each of them (atomic
        # operations), which made the serial twin 2.5x slower than this kernel on one
        # thread (session 27, a 405-rod frame: 52 against 21 us).
        for i in prange(n):
            iy = idx[i] // nx
            ix = idx[i] - iy * nx
            m = 0
            xi = x[i]
            yi = y[i]
            ri = rb[i]
            for s in range(5):
                if s == 0:
                    k = iy * nx + ix
                    q0 = slot[i] + 1  # own cell: only the particles after i
                else:
                    jx = ix + _STENCIL_X[s - 1]
                    jy = iy + _STENCIL_Y[s - 1]
                    if jy >= ny:
                        continue
                    if period > 0.0:
                        jx = jx % nx
                    elif jx < 0 or jx >= nx:
                        continue
                    k = jy * nx + jx
                    q0 = start[k]
                for q in range(q0, start[k + 1]):
                    j = items[q]
                    near, shift = nearest_image_overlap(xi, yi, ri, x[j], y[j], rb[j], period)
                    if near:
                        if m < width:
                            rows_j[i, m] = j
                            rows_dx[i, m] = shift
                        m += 1
            counts[i] = m  # the full count: a row that overflowed is redone wider
        widest = 0
        for i in range(n):
            widest = max(widest, counts[i])
        if widest <= width:
            break
        width = widest
    first = np.zeros(n + 1, dtype=np.int64)
    for i in range(n):
        first[i + 1] = first[i] + counts[i]
    pj = np.empty(first[n], dtype=np.int64)
    pdx = np.empty(first[n])
    for i in prange(n):
        for m in range(counts[i]):
            pj[first[i] + m] = rows_j[i, m]
            pdx[first[i] + m] = rows_dx[i, m]
    return first, pj, pdx
