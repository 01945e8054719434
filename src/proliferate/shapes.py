"""Particle geometry: sizes, areas and polar moments (MODEL.md, Shapes).

Units: a rod's birth area is 1, so the fixed width is ``W = sqrt(2 / a_d)``.  The length
along the growth axis is ``L(g) = (1 + g) a_d W / 2``; the aspect ratio ``L/W`` is linear
in the growth progress ``g``.

Rod (rounded rectangle): corner radius ``R_c = min(1, a_d/2) W/2``, area
``L W - (4 - pi) R_c^2``.  Ellipse: semi-axes ``L/2`` and ``W/2``, area ``pi L W / 4``.
Polar moments ``J = int |r|^2 dA`` about the centre give the rotational mobility.
"""

import numpy as np
from ._numba import jit

ROD = 0
ELLIPSE = 1
SHAPES = {"rod": ROD, "ellipse": ELLIPSE}

@jit()
def width_from_aspect(a_d):
    """Fixed width W: a newborn rod of division aspect a_d has area 1."""
    return np.sqrt(2.0 / a_d)


@jit()
def rod_corner_radius(a_d, width):
    """Largest constant corner rounding that every rod of the run admits."""
    return min(1.0, 0.5 * a_d) * 0.5 * width


def run_geometry(shape, a_d):
    """Fixed width W and corner radius R_c of a run (R_c = 0 for ellipses)."""
    width = width_from_aspect(a_d)
    return width, (rod_corner_radius(a_d, width) if shape == ROD else 0.0)


@jit()
def particle_length(g, a_d, width):
    return (1.0 + g) * a_d * width * 0.5


@jit()
def rod_area(length, width, rc):
    return length * width - (4.0 - np.pi) * rc * rc


@jit()
def rod_polar_moment(length, width, rc):
    """Exact J of a rounded rectangle: a cross of three rectangles plus four quarter disks."""
    hx = 0.5 * length - rc
    hy = 0.5 * width - rc
    a = length
    b = width - 2.0 * rc
    j = a * b * (a * a + b * b) / 12.0
    a2 = length - 2.0 * rc
    b2 = rc
    y0 = hy + 0.5 * rc
    j += 2.0 * (a2 * b2 * (a2 * a2 + b2 * b2) / 12.0 + a2 * b2 * y0 * y0)
    quarter = (hx * hx + hy * hy) * np.pi * rc * rc / 4.0 + 2.0 * (hx + hy) * rc**3 / 3.0 + np.pi * rc**4 / 8.0
    return j + 4.0 * quarter


@jit()
def ellipse_area(length, width):
    return np.pi * length * width / 4.0


@jit()
def ellipse_polar_moment(length, width):
    return ellipse_area(length, width) * (length * length + width * width) / 16.0


@jit()
def area(shape, length, width, rc):
    if shape == ROD:
        return rod_area(length, width, rc)
    return ellipse_area(length, width)


@jit()
def polar_moment(shape, length, width, rc):
    if shape == ROD:
        return rod_polar_moment(length, width, rc)
    return ellipse_polar_moment(length, width)


@jit()
def bounding_radius(shape, length, width, rc):
    """Distance from the centre to the farthest outline point."""
    if shape == ROD:
        hx = max(0.5 * length - rc, 0.0)
        hy = max(0.5 * width - rc, 0.0)
        return np.sqrt(hx * hx + hy * hy) + rc
    return 0.5 * max(length, width)


def interaction_range(shape, a_d):
    """Largest centre distance at which two particles of a run can touch: twice the
    bounding radius just before division (1% margin for g slightly above 1)."""
    width, rc = run_geometry(shape, a_d)
    return 2.0 * bounding_radius(shape, 1.01 * a_d * width, width, rc)


def ensemble_aspect(a_d, mean_g):
    """a_e = (1 + <g>) a_d / 2, with <g> from the run's growth-rate bounds
    (``growth.mean_growth_progress``)."""
    return (1.0 + mean_g) * a_d / 2.0
