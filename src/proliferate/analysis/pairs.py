"""Pairwise orientation statistics of touching particles.

Touching is decided by the real shapes, through the engine's contact kernels (rods:
outlines within ``R_c1 + R_c2``; ellipses: intersecting or contained outlines).  The
relative angle ``|phi_i - phi_j|`` is folded onto [0, 90] degrees (nematic symmetry).
"""

import numpy as np

from ..engine import dynamics as D
from ..engine.neighbours import candidate_pairs, point_grid
from ..shapes import SHAPES, run_geometry


def touching_pairs(x, y, theta, length, shape, a_d, period_x=None):
    """(i, j) of the touching pairs of one frame."""
    y = np.ascontiguousarray(y, dtype=float)
    theta = np.ascontiguousarray(theta, dtype=float)
    n = len(x)
    code = SHAPES[shape]
    W, rc = run_geometry(code, a_d)
    g = np.asarray(length, dtype=float) / (a_d * W / 2.0) - 1.0  # inverse of L(g)
    L, c, s, hx, hy, rb, mut, mur = (np.empty(n) for _ in range(8))
    D.particle_geometry(n, code, a_d, W, rc, 1.0, g, theta, L, c, s, hx, hy, rb, mut, mur)
    x, x0, y0, cell, nx, ny, period = point_grid(x, y, 2 * rb.max(), period_x)
    if period and nx < 3:
        raise ValueError("channel too narrow for the cell lists")
    first, pj, pdx = candidate_pairs(n, x, y, rb, x0, y0, cell, nx, ny, period)
    _out, kind, _m = D.pair_forces(n, code, x, y, c, s, hx, hy, rc, 1.0, True, first, pj, pdx)
    pi = np.repeat(np.arange(n), np.diff(first))
    keep = kind != D.PAIR_NONE
    return pi[keep], pj[keep]


def folded_angle_deg(theta_i, theta_j):
    """|phi_i - phi_j| folded onto [0, 90] degrees."""
    d = np.mod(np.asarray(theta_i) - np.asarray(theta_j), np.pi)
    return np.degrees(np.minimum(d, np.pi - d))


def pair_angle_histogram(angles_deg, bins=18):
    """Normalised histogram (density per degree) on [0, 90]; returns (density, edges)."""
    return np.histogram(angles_deg, bins=bins, range=(0.0, 90.0), density=True)
