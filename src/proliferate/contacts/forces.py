"""Force laws on top of the contact geometry (MODEL.md, section Contacts).

Every pair kernel returns ``(fx, fy, tau1, tau2, cx, cy, measure)``: the force on
particle 1 (particle 2 feels exactly ``-F``), the torques about each particle's own
centre, the contact point used for the stress virial, and an overlap measure for the
engine's sanity checks (rods: penetration depth ``R_c1 + R_c2 - |delta|``; ellipses: the
total chord length).  All zero when the particles do not touch.

Rods (Hertz)::

    F = (Y/2) sqrt(R_eff) (R_c1 + R_c2 - |delta|)^{3/2} delta/|delta|,
    R_eff = R_c1 R_c2 / (R_c1 + R_c2)  (= R_c/2 for equal radii, the paper's law)

applied at the midpoint of the two frame contact points.  Where along near-parallel
facing sides those points sit is the contact-point rule: ``closest`` (default, the
paper's) the closest points (midpoint for exactly parallel sides), ``load_centroid``
(ours) the centroid of the overlap depth, or the closest points smoothed at a fraction of
the depth (``rod_contact_smoothing``); see ``rounded_rect.frame_contact``.

Ellipses (chord law): for each chord from an outline point where ellipse 1 enters
ellipse 2 to the next point where it leaves (counter-clockwise along ellipse 1), a force
``k_e * rot90(p_b - p_a)`` on 1 at the chord midpoint: magnitude ``k_e |c|``, normal to
the chord, pointing into 1.  Two points give one chord; four points (crossing ellipses)
give two, and the forces and torques of both are summed; this pairing closes the overlap
polygon, so Newton's third law and the torque balance hold exactly.  For chords
spanning less than half the outline this is MODEL.md's rule ``u . (r_i - m) > 0``; it
stays continuous beyond that.  Containment (one outline wholly inside the other, or
coincident ellipses): a force ``k_e * 2 min(a, b)`` of the inner ellipse along the line
of centres (``+n_1`` when the centres coincide), no torque; the engine counts it.
"""

import numpy as np
from .._numba import jit

from .ellipse import (
    CONTAINED_1_IN_2,
    CROSSING,
    DISJOINT,
    _semi_axes,
    chord_midangle,
    circle_to_world_offset,
    ellipse_pair_geometry,
    separated,
    solve_in_first_frame,
    swapped_kind,
)
from .rounded_rect import contact_smoothing, frame_contact, frame_half_extents, frames_apart


@jit(inline="always")  # into shapes.rod.contact and rod.contact_inlined: one call fewer per candidate pair
def rod_pair_force(x1, y1, c1, s1, hx1, hy1, rc1, x2, y2, c2, s2, hx2, hy2, rc2, stiffness, smoothing):
    """Hertzian repulsion between two rounded rectangles given by their inner frames.

    The magnitude and direction follow from the closest points; ``smoothing`` selects
    where the force acts along near-parallel facing sides (0 the closest points, 1 the
    load centroid; see ``frame_contact``)."""
    if frames_apart(x1, y1, c1, s1, hx1, hy1, x2, y2, c2, s2, hx2, hy2, rc1 + rc2):
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    sd, p1x, p1y, p2x, p2y, nx, ny = frame_contact(
        x1, y1, c1, s1, hx1, hy1, x2, y2, c2, s2, hx2, hy2, rc1 + rc2, smoothing
    )
    h = rc1 + rc2 - sd
    if h <= 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    reff = rc1 * rc2 / (rc1 + rc2)
    f = 0.5 * stiffness * np.sqrt(reff) * h * np.sqrt(h)
    fx = f * nx
    fy = f * ny
    cx = 0.5 * (p1x + p2x)
    cy = 0.5 * (p1y + p2y)
    tau1 = (cx - x1) * fy - (cy - y1) * fx
    tau2 = -((cx - x2) * fy - (cy - y2) * fx)
    return fx, fy, tau1, tau2, cx, cy, h


# The ellipse chain (this, solved_ellipse_pair_force, _ellipse_pair_force,
# ellipse.ellipse_pair_geometry, ellipse.circle_frame_roots) is inlined into one cached
# function, shapes.ellipse.pair: a call of each, passing the scratch arrays, made the pair
# kernel 1.3x dearer (618 against 477 us on a 482-ellipse frame, session 19; the results
# are the same to the bit).  shapes.ellipse.pair stays a call: inlined into the parallel
# pair kernel, which is never cached, it would be compiled in every process (57 s, not 17).
@jit(inline="always")
def ellipse_pair_force(x1, y1, c1, s1, a1, b1, x2, y2, c2, s2, a2, b2, stiffness, roots, entering):
    """Chord-law repulsion between two ellipses; ``roots``/``entering`` are scratch (6,).

    Returns the common tuple plus the pair's kind (DISJOINT, CROSSING, CONTAINED_*) and
    its number of intersection points.

    The outlines are intersected in the frame of the smaller ellipse (see
    ``ellipse.solve_in_first_frame``): a small ellipse that barely pokes out of a large
    one is resolved where its dip stands out of the rounding of f.  A pair that a
    separating axis proves disjoint (most candidate pairs of elongated ellipses) is
    returned as such without the root search, with the same zeros the search gives.
    """
    if separated(x1, y1, c1, s1, a1, b1, x2, y2, c2, s2, a2, b2):
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, DISJOINT, 0
    return solved_ellipse_pair_force(x1, y1, c1, s1, a1, b1, x2, y2, c2, s2, a2, b2, stiffness, roots, entering)


@jit(inline="always")
def solved_ellipse_pair_force(x1, y1, c1, s1, a1, b1, x2, y2, c2, s2, a2, b2, stiffness, roots, entering):
    """:func:`ellipse_pair_force` by the root search alone, for every pair (the
    reference the separating-axis shortcut is tested and benchmarked against)."""
    if solve_in_first_frame(a1, b1, a2, b2):
        return _ellipse_pair_force(x1, y1, c1, s1, a1, b1, x2, y2, c2, s2, a2, b2, stiffness, roots, entering)
    fx, fy, t2, t1, cx, cy, m, kind, n = _ellipse_pair_force(
        x2, y2, c2, s2, a2, b2, x1, y1, c1, s1, a1, b1, stiffness, roots, entering
    )
    return -fx, -fy, t1, t2, cx, cy, m, swapped_kind(kind), n


@jit(inline="always")
def _ellipse_pair_force(x1, y1, c1, s1, a1, b1, x2, y2, c2, s2, a2, b2, stiffness, roots, entering):
    """The chord law, solved in the circle frame of ellipse 1."""
    kind, n, A, B, C, D, E = ellipse_pair_geometry(
        x1, y1, c1, s1, a1, b1, x2, y2, c2, s2, a2, b2, roots, entering
    )
    if kind == DISJOINT:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, kind, 0
    wx = x2 - x1
    wy = y2 - y1
    if kind != CROSSING:
        d = np.sqrt(wx * wx + wy * wy)
        if d > 0.0:
            ex = -wx / d
            ey = -wy / d
        else:
            ex = c1
            ey = s1
        if kind == CONTAINED_1_IN_2:
            width = 2.0 * min(a1, b1)
        else:
            width = 2.0 * min(a2, b2)
        f = stiffness * width
        return f * ex, f * ey, 0.0, 0.0, x1 + 0.5 * wx, y1 + 0.5 * wy, width, kind, 0
    fx = 0.0
    fy = 0.0
    tau1 = 0.0
    tau2 = 0.0
    mxs = 0.0
    mys = 0.0
    total = 0.0
    first = 0 if entering[0] else 1
    nchords = 0
    for j in range(first, n, 2):
        tb = roots[j + 1] if j + 1 < n else roots[0]
        tm, half = chord_midangle(roots[j], tb, A, B, C, D, E)
        sh = np.sin(half)
        ch = np.cos(half)
        sm = np.sin(tm)
        cm = np.cos(tm)
        chx, chy = circle_to_world_offset(c1, s1, a1, b1, -2.0 * sh * sm, 2.0 * sh * cm)
        mx, my = circle_to_world_offset(c1, s1, a1, b1, ch * cm, ch * sm)
        Fx = -stiffness * chy
        Fy = stiffness * chx
        fx += Fx
        fy += Fy
        tau1 += mx * Fy - my * Fx
        tau2 -= (mx - wx) * Fy - (my - wy) * Fx
        mxs += mx
        mys += my
        total += np.sqrt(chx * chx + chy * chy)
        nchords += 1
    return fx, fy, tau1, tau2, x1 + mxs / nchords, y1 + mys / nchords, total, kind, n


def rod_contact_force(r1, r2, stiffness, rule="closest", smoothing=0.0):
    """Force on rod 1 from rod 2, ``r = (x, y, theta, length, width, corner_radius)``;
    ``rule`` and ``smoothing`` as ``rod_contact_point`` and ``rod_contact_smoothing``.

    Returns ``(force (2,), torque1, torque2, contact_point (2,), overlap)``.
    """
    x1, y1, t1, L1, W1, R1 = (float(v) for v in r1)
    x2, y2, t2, L2, W2, R2 = (float(v) for v in r2)
    hx1, hy1 = frame_half_extents(L1, W1, R1)
    hx2, hy2 = frame_half_extents(L2, W2, R2)
    fx, fy, ta, tb, cx, cy, h = rod_pair_force(
        x1, y1, np.cos(t1), np.sin(t1), hx1, hy1, R1,
        x2, y2, np.cos(t2), np.sin(t2), hx2, hy2, R2, float(stiffness),
        contact_smoothing(rule, smoothing),
    )
    return np.array([fx, fy]), ta, tb, np.array([cx, cy]), h


def ellipse_contact_force(e1, e2, stiffness):
    """Force on ellipse 1 from ellipse 2, ``e = (x, y, theta, length, width)``.

    Returns ``(force (2,), torque1, torque2, contact_point (2,), chord_length, kind)``
    with ``kind`` one of "disjoint", "crossing", "contained".
    """
    x1, y1, t1, a1, b1 = _semi_axes(e1)
    x2, y2, t2, a2, b2 = _semi_axes(e2)
    roots = np.empty(6)
    entering = np.empty(6, dtype=np.bool_)
    fx, fy, ta, tb, cx, cy, m, kind, _n = ellipse_pair_force(
        x1, y1, np.cos(t1), np.sin(t1), a1, b1,
        x2, y2, np.cos(t2), np.sin(t2), a2, b2, float(stiffness), roots, entering,
    )
    name = {DISJOINT: "disjoint", CROSSING: "crossing"}.get(kind, "contained")
    return np.array([fx, fy]), ta, tb, np.array([cx, cy]), m, name
