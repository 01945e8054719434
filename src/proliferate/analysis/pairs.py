"""Pairwise orientation statistics of touching particles.

Touching is decided by the real shapes, through the engine's contact kernels (rods:
outlines within ``R_c1 + R_c2``; ellipses: intersecting or contained outlines).  The
relative angle ``|phi_i - phi_j|`` is folded onto [0, 90] degrees (nematic symmetry).
"""

import numpy as np

from ..engine import serial
from ..config import validate
from ..engine.model import build, new_work
from ..engine.neighbours import point_grid
from ..shapes import PAIR_NONE, growth_progress
from ..shapes import rod as rod_shape


def contact_model(shape, a_d):
    """The engine's model of a run of this shape and a_d, reduced to deciding contact:
    unit stiffness and friction; rods' force at the load centroid, ellipses' chord law
    without an onset ramp (the kind of a pair depends on neither)."""
    model, _grid = build(validate(dict(shape=shape, aspect=float(a_d), geometry="colony")))
    return model._replace(stiffness=1.0, friction=1.0, smoothing=1.0 if model.shape == rod_shape.CODE else 0.0)


def frame_contacts(x, y, theta, length, shape, a_d, period_x=None):
    """Every touching pair of one frame, through the engine's own pair kernels at unit
    stiffness: ``i, j`` (j's image is ``dx`` away across a periodic side), ``kind``
    (``shapes.PAIR_*``), ``x`` the positions the kernels saw (wrapped into one period),
    ``measure`` (the engine's contact measure, an absolute length:
    rods the overlap ``2 R_c - |delta|``, ellipses the total chord), the unit-stiffness
    force on ``i`` (``fx, fy``) and the contact point (``cx, cy``)."""
    x = np.ascontiguousarray(x, dtype=float)
    y = np.ascontiguousarray(y, dtype=float)
    theta = np.ascontiguousarray(theta, dtype=float)
    n = len(x)
    m = contact_model(shape, a_d)
    g = growth_progress(length, a_d, m.width)
    w = new_work(n)
    serial.particle_bodies(n, m, g, theta, w)
    xs, x0, y0, cell, nx, ny, period = point_grid(x, y, 2 * w.rb.max(), period_x)
    if period and nx < 3:
        raise ValueError("channel too narrow for the cell lists")
    first, pj, pdx = serial.candidate_pairs(n, xs, y, w.rb, x0, y0, cell, nx, ny, period)
    out, kind, measure = serial.pair_forces(n, m, xs, y, w, first, pj, pdx)
    pi = np.repeat(np.arange(n), np.diff(first))
    keep = kind != PAIR_NONE
    i = pi[keep]
    return {"i": i, "j": pj[keep], "x": xs, "y": y, "dx": pdx[keep], "kind": kind[keep], "measure": measure[keep],
            "fx": out[keep, 0], "fy": out[keep, 1],
            "cx": xs[i] + out[keep, 4], "cy": y[i] + out[keep, 5]}


def touching_pairs(x, y, theta, length, shape, a_d, period_x=None):
    """(i, j) of the touching pairs of one frame."""
    c = frame_contacts(x, y, theta, length, shape, a_d, period_x)
    return c["i"], c["j"]


def folded_angle_deg(theta_i, theta_j):
    """|phi_i - phi_j| folded onto [0, 90] degrees."""
    d = np.mod(np.asarray(theta_i) - np.asarray(theta_j), np.pi)
    return np.degrees(np.minimum(d, np.pi - d))


def pair_angle_histogram(angles_deg, bins=18):
    """Normalised histogram (density per degree) on [0, 90]; returns (density, edges)."""
    return np.histogram(angles_deg, bins=bins, range=(0.0, 90.0), density=True)
