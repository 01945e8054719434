"""Contact potentials: the energies whose gradients are the contact forces (issue 10).

The implicit integrator minimises the incremental potential of a step, so it needs the
potential itself, not only its gradient.  Both force laws of ``contacts.forces`` are
conservative:

- rods (Hertz on the frame distance ``|delta|``):
  ``U = (Y/5) sqrt(R_eff) h^{5/2}``, ``h = R_c1 + R_c2 - |delta|``.  Its gradient is the
  Hertz force along the frame normal, with the torque of that force at the closest
  points (envelope theorem), i.e. exactly the ``closest`` contact-point rule.  The
  ``load_centroid`` rule moves the point along near-parallel sides: same forces, other
  torques, so it is *not* the gradient of this (or any) potential.
- ellipses (chord law): ``U = k_e A``, ``A`` the area of the overlap of the two
  outlines.  The derivative of ``A`` under a translation of one ellipse is the closing
  chord's normal times its length, under a rotation the torque of that force about the
  chord's midpoint: the chord law.  ``A`` is the polygon of the intersection points (in
  order around the overlap) plus one elliptic segment per boundary arc, each an affine
  image of a circle segment, ``a b (t - sin t) / 2``.
- walls: the same laws with the wall as the other body (rods: ``R_eff = R_c``; ellipses:
  the segment the wall cuts off).

Containment (one ellipse inside the other, an error state the engine counts) has the
inner ellipse's area as its energy, continuous with the crossing case; its force is not
the gradient there.
"""

import numpy as np

from .._numba import jit
from .ellipse import CROSSING, DISJOINT, chord_midangle, circle_to_world_offset, ellipse_pair_geometry, separated, solve_in_first_frame
from .rounded_rect import frame_contact, frames_apart

_TWO_PI = 2.0 * np.pi


@jit(inline="always")
def segment_shape(t):
    """``t - sin t`` without cancellation for small central angles ``t``."""
    if t < 1e-2:
        t2 = t * t
        return t * t2 * (1.0 / 6.0 - t2 * (1.0 / 120.0 - t2 / 5040.0))
    return t - np.sin(t)


@jit()
def hertz_energy(stiffness, reff, h):
    """Energy of the Hertz law ``F = (Y/2) sqrt(R_eff) h^{3/2}`` at overlap ``h``."""
    if h <= 0.0:
        return 0.0
    return 0.2 * stiffness * np.sqrt(reff) * h * h * np.sqrt(h)


@jit()
def rod_pair_energy(x1, y1, c1, s1, hx1, hy1, rc1, x2, y2, c2, s2, hx2, hy2, rc2, stiffness):
    """Hertz potential of two rounded rectangles given by their inner frames."""
    if frames_apart(x1, y1, c1, s1, hx1, hy1, x2, y2, c2, s2, hx2, hy2, rc1 + rc2):
        return 0.0
    sd, _p1x, _p1y, _p2x, _p2y, _nx, _ny = frame_contact(x1, y1, c1, s1, hx1, hy1, x2, y2, c2, s2, hx2, hy2, 0.0, 0.0)
    return hertz_energy(stiffness, rc1 * rc2 / (rc1 + rc2), rc1 + rc2 - sd)


@jit(inline="always")
def _unit_coords(px, py, c, s, a, b):
    """A world offset from an ellipse's centre in that ellipse's unit-circle frame."""
    return (c * px + s * py) / a, (-s * px + c * py) / b


@jit()
def _ccw_angle(u1, v1, u2, v2):
    """Counter-clockwise angle in [0, 2 pi) from unit vector 1 to unit vector 2 (tiny
    negative angles from rounding count as zero, never as a full turn)."""
    t = np.arctan2(u1 * v2 - v1 * u2, u1 * u2 + v1 * v2)
    if t < 0.0:
        if t > -1e-9:
            return 0.0
        t += _TWO_PI
    return t


@jit()
def _overlap_area(x1, y1, c1, s1, a1, b1, x2, y2, c2, s2, a2, b2, roots, entering):
    """Area of the overlap of two ellipses, solved in the circle frame of ellipse 1."""
    kind, n, A, B, C, D, E = ellipse_pair_geometry(x1, y1, c1, s1, a1, b1, x2, y2, c2, s2, a2, b2, roots, entering)
    if kind == DISJOINT:
        return 0.0
    if kind != CROSSING:
        return np.pi * min(a1 * b1, a2 * b2)
    wx = x2 - x1
    wy = y2 - y1
    first = 0 if entering[0] else 1
    nch = 0
    # chord ends (world offsets from ellipse 1's centre), in order around the overlap
    ends = np.empty((3, 4))
    area = 0.0
    for j in range(first, n, 2):
        tb = roots[j + 1] if j + 1 < n else roots[0]
        tm, half = chord_midangle(roots[j], tb, A, B, C, D, E)
        ax, ay = circle_to_world_offset(c1, s1, a1, b1, np.cos(tm - half), np.sin(tm - half))
        bx, by = circle_to_world_offset(c1, s1, a1, b1, np.cos(tm + half), np.sin(tm + half))
        ends[nch, 0] = ax
        ends[nch, 1] = ay
        ends[nch, 2] = bx
        ends[nch, 3] = by
        area += 0.5 * a1 * b1 * segment_shape(2.0 * half)  # arc of 1 inside 2
        nch += 1
    for k in range(nch):
        # arc of 2 inside 1: from this chord's leaving end to the next chord's entering end
        kn = (k + 1) % nch
        u1, v1 = _unit_coords(ends[k, 2] - wx, ends[k, 3] - wy, c2, s2, a2, b2)
        u2, v2 = _unit_coords(ends[kn, 0] - wx, ends[kn, 1] - wy, c2, s2, a2, b2)
        area += 0.5 * a2 * b2 * segment_shape(_ccw_angle(u1, v1, u2, v2))
    if nch > 1:  # the polygon of the points (a two-point lens has none)
        poly = 0.0
        for k in range(nch):
            kn = (k + 1) % nch
            poly += ends[k, 0] * ends[k, 3] - ends[k, 1] * ends[k, 2]
            poly += ends[k, 2] * ends[kn, 1] - ends[k, 3] * ends[kn, 0]
        area += 0.5 * poly
    return area


@jit()
def ellipse_overlap_area(x1, y1, c1, s1, a1, b1, x2, y2, c2, s2, a2, b2, roots, entering):
    """Overlap area of two ellipses (semi-axes ``a, b``), solved in the smaller one's
    frame like the chord law; ``roots``/``entering`` are scratch (6,).  Zero at once for
    a pair a separating axis proves disjoint."""
    if separated(x1, y1, c1, s1, a1, b1, x2, y2, c2, s2, a2, b2):
        return 0.0
    if solve_in_first_frame(a1, b1, a2, b2):
        return _overlap_area(x1, y1, c1, s1, a1, b1, x2, y2, c2, s2, a2, b2, roots, entering)
    return _overlap_area(x2, y2, c2, s2, a2, b2, x1, y1, c1, s1, a1, b1, roots, entering)


@jit()
def rod_wall_energy(side, xi, yi, ci, si, hx, hy, rc, stiffness, wall_x):
    """Hertz potential against the flat wall at x = side * wall_x (R_eff = R_c)."""
    # the frame's furthest extent towards the wall (its support point)
    ext = hx * abs(ci) + hy * abs(si)
    d = wall_x - side * xi - ext
    return hertz_energy(stiffness, rc, rc - d)


@jit()
def ellipse_wall_energy(side, xi, yi, ci, si, a, b, stiffness, wall_x):
    """``k_e`` times the segment of the ellipse beyond the wall at x = side * wall_x."""
    hsup = np.sqrt(a * a * ci * ci + b * b * si * si)
    d = wall_x - side * xi
    if d >= hsup:
        return 0.0
    d = max(d, -hsup)
    # half the central angle of the cut in the unit-circle frame: cos(phi) = d / hsup
    phi = np.arctan2(np.sqrt((hsup - d) * (hsup + d)), d)
    return stiffness * 0.5 * a * b * segment_shape(2.0 * phi)


def rod_contact_energy(r1, r2, stiffness):
    """Hertz potential of two rods ``r = (x, y, theta, length, width, corner_radius)``."""
    from .rounded_rect import frame_half_extents

    x1, y1, t1, L1, W1, R1 = (float(v) for v in r1)
    x2, y2, t2, L2, W2, R2 = (float(v) for v in r2)
    hx1, hy1 = frame_half_extents(L1, W1, R1)
    hx2, hy2 = frame_half_extents(L2, W2, R2)
    return rod_pair_energy(x1, y1, np.cos(t1), np.sin(t1), hx1, hy1, R1,
                           x2, y2, np.cos(t2), np.sin(t2), hx2, hy2, R2, float(stiffness))


def ellipse_contact_energy(e1, e2, stiffness):
    """``k_e`` times the overlap area of two ellipses ``e = (x, y, theta, length, width)``."""
    from .ellipse import _semi_axes

    x1, y1, t1, a1, b1 = _semi_axes(e1)
    x2, y2, t2, a2, b2 = _semi_axes(e2)
    roots = np.empty(6)
    entering = np.empty(6, dtype=np.bool_)
    return float(stiffness) * ellipse_overlap_area(x1, y1, np.cos(t1), np.sin(t1), a1, b1,
                                                   x2, y2, np.cos(t2), np.sin(t2), a2, b2, roots, entering)
