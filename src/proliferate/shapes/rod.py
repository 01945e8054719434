"""Rods: rounded rectangles of fixed width W and corner radius R_c (MODEL.md, Shapes),
pushed apart by the Hertz law of their inner frames (``contacts.rounded_rect``,
``contacts.forces``).

Corner radius ``R_c = min(1, a_d/2) W/2``, area ``L W - (4 - pi) R_c^2``.  The pair
kernel works on the inner frame: half-extents ``hx = L/2 - R_c``, ``hy = W/2 - R_c``.
"""

import numpy as np

from .._numba import inlined, jit
from ..contacts.forces import rod_pair_force
from ..contacts.potentials import rod_pair_energy, rod_wall_energy
from ..param import Param as P
from .common import PAIR_CONTACT, PAIR_DEEP, PAIR_NONE, Shape, long_aspect_stiffness

CODE = 0

PARAMETERS = {
    "rod_stiffness": P(1.7e5, float, "Hertz prefactor Y of the rod contact law (median overlap <= 2% W at the centre of the default channel; used times a_d / 4 above a_d = 4, docs/model.md)", minimum=0.0, exclusive_minimum=True, ours=True),
    "rod_contact_point": P("closest", str, "where a rod contact force acts along near-parallel sides: the closest points of the inner frames (the paper's rule; midpoint only if exactly parallel), or the centroid of the overlap depth (cheaper explicitly, changes the ordered rods' stresses: docs/model.md)", choices=("closest", "load_centroid"), ours=True),
    "rod_contact_smoothing": P(0.0, float, "closest rule only: the force acts at the centroid of the part of a contact whose gap is within this fraction of its depth of the smallest gap (0: the paper's closest points; a near-parallel pair's torque then turns continuous at that scale; 1 would be load_centroid; docs/model.md)", minimum=0.0, maximum=0.999, ours=True),
    "max_overlap": P(0.5, float, "stop if a rod contact's overlap 2R_c - |delta| exceeds this fraction of W", minimum=0.0, exclusive_minimum=True),
}


@jit()
def corner_radius(a_d, width):
    """Largest constant corner rounding that every rod of the run admits."""
    return min(1.0, 0.5 * a_d) * 0.5 * width


@jit()
def area(length, width, rc):
    return length * width - (4.0 - np.pi) * rc * rc


@jit()
def polar_moment(length, width, rc):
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
def body(length, width, rc):
    """(hx, hy, A, J, r_b): inner-frame half-extents, area, polar moment, bounding radius."""
    hx = max(0.5 * length - rc, 0.0)
    hy = max(0.5 * width - rc, 0.0)
    return hx, hy, area(length, width, rc), polar_moment(length, width, rc), np.sqrt(hx * hx + hy * hy) + rc


@jit()
def contact(x1, y1, c1, s1, hx1, hy1, x2, y2, c2, s2, hx2, hy2, rc, stiffness, smoothing):
    """Hertz contact of two rods of corner radius rc: (fx, fy, tau1, tau2, cx, cy,
    overlap depth, kind); deep when the inner frames interpenetrate.  Scalars only: the
    rods need no scratch (``shapes.kernels.pair_plain``)."""
    fx, fy, t1, t2, cx, cy, h = rod_pair_force(
        x1, y1, c1, s1, hx1, hy1, rc, x2, y2, c2, s2, hx2, hy2, rc, stiffness, smoothing,
    )
    kind = PAIR_NONE
    if h > 0.0:
        kind = PAIR_DEEP if h > 2.0 * rc else PAIR_CONTACT
    return fx, fy, t1, t2, cx, cy, h, kind


contact_inlined = inlined(contact)  # for shapes.kernels.pair_plain_inlined


@jit()
def pair(x1, y1, c1, s1, hx1, hy1, x2, y2, c2, s2, hx2, hy2, rc, stiffness, smoothing, roots, entering):
    """:func:`contact` with the shapes' common signature (the scratch goes unused)."""
    return contact(x1, y1, c1, s1, hx1, hy1, x2, y2, c2, s2, hx2, hy2, rc, stiffness, smoothing)


@jit()
def pair_energy(x1, y1, c1, s1, hx1, hy1, x2, y2, c2, s2, hx2, hy2, rc, stiffness, roots, entering):
    """Hertz potential of the pair (its gradient is ``pair`` with the closest rule)."""
    return rod_pair_energy(x1, y1, c1, s1, hx1, hy1, rc, x2, y2, c2, s2, hx2, hy2, rc, stiffness)


@jit()
def wall_energy(side, xi, yi, ci, si, hx, hy, rc, stiffness, wall_x):
    return rod_wall_energy(side, xi, yi, ci, si, hx, hy, rc, stiffness, wall_x)


@jit()
def wall_side(side, xi, yi, ci, si, hx, hy, rc, stiffness, wall_x):
    """Hertz contact with the flat wall at x = side * wall_x (R_eff = R_c): (touching,
    force magnitude, lever x, lever y, overlap)."""
    # frame support point towards the wall; a flat side uses its midpoint
    su = 0.0 if abs(ci) <= 1e-12 else side * np.sign(ci)
    sv = 0.0 if abs(si) <= 1e-12 else -side * np.sign(si)
    px = xi + su * hx * ci - sv * hy * si
    py = yi + su * hx * si + sv * hy * ci
    d = wall_x - side * px
    h = rc - d
    if h <= 0.0:
        return False, 0.0, 0.0, 0.0, 0.0
    f = 0.5 * stiffness * np.sqrt(rc) * h * np.sqrt(h)
    return True, f, px + side * 0.5 * d - xi, py - yi, h


def outline(x, y, theta, length, width, rc, n_arc=6):
    """Polygon (k, 2) of the rounded-rectangle outline."""
    hx, hy = max(length / 2 - rc, 0.0), max(width / 2 - rc, 0.0)
    pts = []
    for cx, cy, a0 in ((hx, hy, 0.0), (-hx, hy, np.pi / 2), (-hx, -hy, np.pi), (hx, -hy, 1.5 * np.pi)):
        a = a0 + np.linspace(0, np.pi / 2, n_arc)
        pts.append(np.column_stack([cx + rc * np.cos(a), cy + rc * np.sin(a)]))
    p = np.concatenate(pts)
    c, s = np.cos(theta), np.sin(theta)
    return np.column_stack([x + c * p[:, 0] - s * p[:, 1], y + s * p[:, 0] + c * p[:, 1]])


def birth_protrusion(a_d):
    """How far a newborn daughter stands out of its mother's outline, in W: 0, since a rod's
    daughters (half the length, same width and corner radius, at r +- (L/4) n) lie inside
    their mother: each shares her end cap and her straight sides."""
    return 0.0


SHAPE = Shape(
    name="rod", code=CODE, noun="rods", corner_radius=corner_radius, body=body, area_of=area,
    outline=outline, parameters=PARAMETERS, stiffness_key="rod_stiffness",
    contact_measure_key="max_overlap", contact_measure="overlap", deep_counter="n_frame_penetrations",
    hexagonal_packing=False, aspect_stiffness=long_aspect_stiffness, birth_protrusion=birth_protrusion,
)
