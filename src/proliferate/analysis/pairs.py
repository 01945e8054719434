"""Pairwise orientation statistics of touching particles.

Touching is decided by the real shapes, through the engine's contact kernels (rods:
outlines within ``R_c1 + R_c2``; ellipses: intersecting or contained outlines).  The
relative angle ``|phi_i - phi_j|`` is folded onto [0, 90] degrees (nematic symmetry).
"""

import numpy as np

from ..engine import dynamics as D
from ..config import validate
from ..engine.model import build, new_work
from ..engine.neighbours import candidate_pairs, point_grid
from ..shapes import PAIR_NONE, growth_progress


def contact_model(shape, a_d):
    """The engine's model of a run of this shape and a_d, reduced to deciding contact:
    unit stiffness and friction, the force at the load centroid (the kind of a pair
    does not depend on either)."""
    model, _grid = build(validate(dict(shape=shape, aspect=float(a_d), geometry="colony")))
    return model._replace(stiffness=1.0, friction=1.0, centroid=True)


def touching_pairs(x, y, theta, length, shape, a_d, period_x=None):
    """(i, j) of the touching pairs of one frame."""
    y = np.ascontiguousarray(y, dtype=float)
    theta = np.ascontiguousarray(theta, dtype=float)
    n = len(x)
    m = contact_model(shape, a_d)
    g = growth_progress(length, a_d, m.width)
    w = new_work(n)
    D.particle_bodies(n, m, g, theta, w)
    x, x0, y0, cell, nx, ny, period = point_grid(x, y, 2 * w.rb.max(), period_x)
    if period and nx < 3:
        raise ValueError("channel too narrow for the cell lists")
    first, pj, pdx = candidate_pairs(n, x, y, w.rb, x0, y0, cell, nx, ny, period)
    _out, kind, _m = D.pair_forces(n, m, x, y, w, first, pj, pdx)
    pi = np.repeat(np.arange(n), np.diff(first))
    keep = kind != PAIR_NONE
    return pi[keep], pj[keep]


def folded_angle_deg(theta_i, theta_j):
    """|phi_i - phi_j| folded onto [0, 90] degrees."""
    d = np.mod(np.asarray(theta_i) - np.asarray(theta_j), np.pi)
    return np.degrees(np.minimum(d, np.pi - d))


def pair_angle_histogram(angles_deg, bins=18):
    """Normalised histogram (density per degree) on [0, 90]; returns (density, edges)."""
    return np.histogram(angles_deg, bins=bins, range=(0.0, 90.0), density=True)
