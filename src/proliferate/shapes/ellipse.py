"""Ellipses: semi-axes L/2 and W/2 (MODEL.md, Shapes), pushed apart by the chord law
(``contacts.ellipse``, ``contacts.forces``).  Area ``pi L W / 4``; the pair kernel takes
the semi-axes as its half-extents (``hx = a = L/2``, ``hy = b = W/2``).
"""

import functools

import numpy as np
import scipy.spatial

from .._numba import inlined, jit
from ..contacts.ellipse import CROSSING
from ..contacts.forces import ellipse_pair_force
from ..contacts.potentials import ellipse_overlap_area, ellipse_wall_energy
from ..param import Param as P
from .common import (PAIR_CONTACT, PAIR_CROSSING4, PAIR_DEEP, PAIR_NONE, Shape, long_aspect_stiffness,
                     particle_length, width_from_aspect)

CODE = 1

PARAMETERS = {
    "ellipse_stiffness": P(550.0, float, "chord-law stiffness k_e, force per chord length (largest overlap between settled particles <= 0.1 W over the default grid, with margin; used times a_d / 4 above a_d = 4, docs/model.md)", minimum=0.0, exclusive_minimum=True, ours=True),
    "ellipse_onset_chord": P(0.0, float, "chords shorter than this multiple of W carry k_e |c| (|c| / c_0), not k_e |c|: the force then ramps in like the overlap instead of its square root, so first touch is not infinitely stiff (0: the chord law as written; for rkc; not a gradient, so implicit uses its residual solver; not with channel_walls; docs/model.md)", minimum=0.0, maximum=1.0, ours=True),
    "max_chord": P(2.0, float, "stop if an ellipse contact's chord exceeds this multiple of W (a chord, not a depth: long flanks have long chords at small depths, and a_d = 8 needs about 4; docs/model.md)", minimum=0.0, exclusive_minimum=True),
}


@jit()
def corner_radius(a_d, width):
    return 0.0


@jit()
def area(length, width, rc):
    return np.pi * length * width / 4.0


@jit()
def polar_moment(length, width, rc):
    return area(length, width, rc) * (length * length + width * width) / 16.0


@jit()
def body(length, width, rc):
    """(a, b, A, J, r_b): semi-axes, area, polar moment, bounding radius."""
    return 0.5 * length, 0.5 * width, area(length, width, rc), polar_moment(length, width, rc), 0.5 * max(length, width)


@jit()
def pair(x1, y1, c1, s1, a1, b1, x2, y2, c2, s2, a2, b2, rc, stiffness, smoothing, roots, entering):
    """Chord-law contact of two ellipses: (fx, fy, tau1, tau2, cx, cy, total chord,
    kind); deep when one is contained in the other.  ``smoothing`` is the onset chord
    ``c_0`` (an absolute length, 0 for the chord law as written): a shorter total chord
    carries ``|c| / c_0`` of the chord law's force and torques, so near first touch the
    force grows like the chord squared, i.e. like the overlap depth."""
    fx, fy, t1, t2, cx, cy, h, ek, npts = ellipse_pair_force(
        x1, y1, c1, s1, a1, b1, x2, y2, c2, s2, a2, b2, stiffness, roots, entering,
    )
    kind = PAIR_NONE
    if ek == CROSSING:
        kind = PAIR_CROSSING4 if npts == 4 else PAIR_CONTACT
        if h < smoothing:
            ramp = h / smoothing
            fx, fy, t1, t2 = fx * ramp, fy * ramp, t1 * ramp, t2 * ramp
    elif ek != 0:
        kind = PAIR_DEEP
    return fx, fy, t1, t2, cx, cy, h, kind


pair_inlined = inlined(pair)  # for shapes.kernels.pair_inlined


@jit()
def pair_energy(x1, y1, c1, s1, a1, b1, x2, y2, c2, s2, a2, b2, rc, stiffness, roots, entering):
    """``k_e`` times the overlap area (its gradient is ``pair``)."""
    return stiffness * ellipse_overlap_area(x1, y1, c1, s1, a1, b1, x2, y2, c2, s2, a2, b2, roots, entering)


@jit()
def wall_energy(side, xi, yi, ci, si, a, b, rc, stiffness, wall_x):
    return ellipse_wall_energy(side, xi, yi, ci, si, a, b, stiffness, wall_x)


@jit()
def wall_side(side, xi, yi, ci, si, a, b, rc, stiffness, wall_x):
    """Chord law against the flat wall at x = side * wall_x: (touching, force magnitude,
    lever x, lever y, chord)."""
    hsup = np.sqrt(a * a * ci * ci + b * b * si * si)
    d = wall_x - side * xi  # centre to wall along the outward normal
    if d >= hsup:
        return False, 0.0, 0.0, 0.0, 0.0
    dd = max(d, -hsup)
    chord = 2.0 * a * b * np.sqrt(hsup * hsup - dd * dd) / (hsup * hsup)
    # chord midpoint: centre + d (R diag(a^2, b^2) R^T n) / h^2, n = (side, 0)
    ly = dd * side * (a * a - b * b) * ci * si / (hsup * hsup)
    return True, stiffness * chord, side * dd, ly, chord


def outline(x, y, theta, length, width, rc=0.0, n=24):
    """Polygon (n, 2) of the ellipse outline."""
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    px, py = 0.5 * length * np.cos(t), 0.5 * width * np.sin(t)
    c, s = np.cos(theta), np.sin(theta)
    return np.column_stack([x + c * px - s * py, y + s * px + c * py])


@functools.lru_cache(maxsize=None)
def birth_protrusion(a_d, samples=200_001):
    """How far a newborn daughter stands out of its mother's outline, in units of W.

    MODEL.md's division puts two ellipses of half the length and the full width at
    ``r +- (L/4) n``; near the mother's narrowing ends they are wider than she is (across
    the axis by up to 0.102 W, at 0.74 of her half-length), so a neighbour pressed against
    the mother overlaps a daughter by up to this much more at once.  The largest distance
    of a point of the daughter's outline outside the mother to the mother's outline, both
    outlines sampled densely: 0.077 W at a_d = 1 (exactly 1/sqrt(3) - 1/2), 0.099 W at 4,
    0.102 W as a_d grows (tests/test_overlap.py checks these and polygons)."""
    W = float(width_from_aspect(a_d))
    L = particle_length(1.0, a_d, W)
    mother = outline(0.0, 0.0, 0.0, L, W, n=samples)
    daughter = outline(0.25 * L, 0.0, 0.0, 0.5 * L, W, n=samples // 20)
    outside = (daughter[:, 0] / (0.5 * L)) ** 2 + (daughter[:, 1] / (0.5 * W)) ** 2 > 1.0
    if not outside.any():
        return 0.0
    dist, _ = scipy.spatial.cKDTree(mother).query(daughter[outside])
    return float(dist.max() / W)


SHAPE = Shape(
    name="ellipse", code=CODE, noun="ellipses", corner_radius=corner_radius, body=body, area_of=area,
    outline=outline, parameters=PARAMETERS, stiffness_key="ellipse_stiffness",
    contact_measure_key="max_chord", contact_measure="chord", deep_counter="n_contained",
    hexagonal_packing=True, aspect_stiffness=long_aspect_stiffness, birth_protrusion=birth_protrusion,
)
