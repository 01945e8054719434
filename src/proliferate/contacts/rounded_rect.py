"""Closest points between the inner frames of two rounded rectangles.

A rounded rectangle of total length ``L`` (along ``n = (cos theta, sin theta)``), total
width ``W`` and corner radius ``R_c`` is its *inner frame* -- the rectangle of
half-extents ``hx = L/2 - R_c`` (along ``n``) and ``hy = W/2 - R_c`` (across) -- grown by
a disk of radius ``R_c``.  The frame may be a rectangle, a segment along or across ``n``
(spherocylinders, oblate rods at birth) or a point; one code path serves all of them,
because a degenerate rectangle is still a convex polygon with (repeated) vertices.

Two facts make the kernel short:

* For *disjoint* convex polygons the closest pair of points always contains a vertex of
  one of them, so the distance is the minimum over the 8 vertex-to-solid-rectangle
  distances (a clamp in the other rectangle's frame).  The set of closest pairs is
  convex; when it is not a single pair (parallel flat sides) we return the average of
  its two extreme members, i.e. the midpoint of the overlapping interval, never an
  endpoint (an endpoint would put a spurious torque on ordered rods).
* *Intersecting* frames are detected with the separating-axis test on the four edge
  normals; the penetration depth is the smallest overlap, its axis the contact normal,
  and the contact point the deepest point (or deepest edge midpoint) of the incident
  frame.

Sign convention: ``signed_distance`` is the frame distance, or minus the penetration
depth; ``normal`` is the unit vector from frame 2 to frame 1 (the direction of the force
on 1), so that ``p1 - p2 = signed_distance * normal``.
"""

import numpy as np
from .._numba import jit
from .frames import relative_pose, rotate

# Gaps between facing sides that differ by less than this (relative to the particle
# size) count as equal in the closest-point rule: flat sides parallel to rounding.
TIE_TOLERANCE = 1e-13
# |cos| of the angle between an incident edge and the reference-face normal below which
# the edge counts as lying flat on the face (penetration case).
PARALLEL_TOLERANCE = 1e-10


@jit(inline="always")
def _clamp(v, h):
    if v > h:
        return h
    if v < -h:
        return -h
    return v


@jit(inline="always")
def _sgn(v):
    return 1.0 if v >= 0.0 else -1.0


@jit(inline="always")
def _candidate(k, hxa, hya, dx, dy, c, s, hxb, hyb):
    """Vertex candidate ``k`` in frame A's coordinates (B at ``(dx, dy)``, axes ``(c, s)``).

    k = 0..3: vertex of A against the solid frame B; k = 4..7: vertex of B against A.
    Returns (squared distance, point on A, point on B).
    """
    sx = 1.0 if (k & 1) else -1.0
    sy = 1.0 if (k & 2) else -1.0
    if k < 4:
        ax = sx * hxa
        ay = sy * hya
        # vertex of A in B's frame, clamped onto B
        rx = ax - dx
        ry = ay - dy
        qx = c * rx + s * ry
        qy = -s * rx + c * ry
        qx = _clamp(qx, hxb)
        qy = _clamp(qy, hyb)
        bx = dx + c * qx - s * qy
        by = dy + s * qx + c * qy
    else:
        bx = dx + sx * hxb * c - sy * hyb * s
        by = dy + sx * hxb * s + sy * hyb * c
        ax = _clamp(bx, hxa)
        ay = _clamp(by, hya)
    ex = ax - bx
    ey = ay - by
    return ex * ex + ey * ey, ax, ay, bx, by


@jit(inline="always")
def _incident_point(n_x, n_y, depth_axis_ext, ox, oy, oc, os_, ohx, ohy):
    """Deepest point of the incident frame along ``-n`` (reference frame coordinates).

    The reference face has normal ``n`` (a coordinate axis of the reference frame) and
    extends ``depth_axis_ext`` to either side along the tangent ``t = (-n_y, n_x)``.
    The incident frame has centre ``(ox, oy)``, axes ``(oc, os_)`` and half-extents
    ``ohx, ohy``.  If an incident edge lies flat on the face, the midpoint of the part
    of that edge above the face is returned.
    """
    nu = n_x * oc + n_y * os_  # n . u_o
    nv = -n_x * os_ + n_y * oc  # n . v_o
    su = -_sgn(nu)  # vertex signs that minimise n . p
    sv = -_sgn(nv)
    tx = -n_y
    ty = n_x
    if abs(nu) <= PARALLEL_TOLERANCE and ohx > 0.0:
        # the edge along u_o lies flat on the face: centre and half-vector of that edge
        px = ox - sv * ohy * os_
        py = oy + sv * ohy * oc
        ex, ey = oc * ohx, os_ * ohx
    elif abs(nv) <= PARALLEL_TOLERANCE and ohy > 0.0:
        px = ox + su * ohx * oc
        py = oy + su * ohx * os_
        ex, ey = -os_ * ohy, oc * ohy
    else:
        return (ox + su * ohx * oc - sv * ohy * os_, oy + su * ohx * os_ + sv * ohy * oc)
    # (px, py) is the centre of the flat edge; its half-vector is (ex, ey).
    t0 = (px - ex) * tx + (py - ey) * ty
    t1 = (px + ex) * tx + (py + ey) * ty
    lo = max(min(t0, t1), -depth_axis_ext)
    hi = min(max(t0, t1), depth_axis_ext)
    tm = 0.5 * (lo + hi)
    tp = px * tx + py * ty
    return px + (tm - tp) * tx, py + (tm - tp) * ty


@jit(inline="always")
def _penetration_points(along_x, hxr, hyr, ox, oy, oc, os_, hxo, hyo):
    """Contact of a penetrating frame with the reference face on axis x (``along_x``) or
    y of the reference frame (coordinates of the reference frame; the other frame at
    ``(ox, oy)`` with axes ``(oc, os_)``).  Returns the incident point, the point on the
    reference face above it, and the face normal (from the reference towards the other).
    """
    if along_x:
        nrx, nry, ext, face = _sgn(ox), 0.0, hyr, hxr
    else:
        nrx, nry, ext, face = 0.0, _sgn(oy), hxr, hyr
    qx, qy = _incident_point(nrx, nry, ext, ox, oy, oc, os_, hxo, hyo)
    off = face - (qx * nrx + qy * nry)
    return qx, qy, qx + off * nrx, qy + off * nry, nrx, nry


@jit(inline="always")
def sat_overlaps(dx, dy, c, s, hx1, hy1, hx2, hy2):
    """Overlaps of the two frames' projections on the four edge normals (frame 2 at
    ``(dx, dy)`` with axes ``(c, s)`` in frame 1's coordinates), and frame 2's centre
    on its own axes.  All positive: the frames intersect; otherwise ``-min`` is a lower
    bound on their distance."""
    ac = abs(c)
    as_ = abs(s)
    o0 = hx1 + hx2 * ac + hy2 * as_ - abs(dx)
    o1 = hy1 + hx2 * as_ + hy2 * ac - abs(dy)
    dub = dx * c + dy * s
    dvb = -dx * s + dy * c
    o2 = hx2 + hx1 * ac + hy1 * as_ - abs(dub)
    o3 = hy2 + hx1 * as_ + hy1 * ac - abs(dvb)
    return o0, o1, o2, o3, dub, dvb


@jit(inline="always")
def frames_apart(x1, y1, c1, s1, hx1, hy1, x2, y2, c2, s2, hx2, hy2, reach):
    """True if a separating axis already proves the frames farther apart than ``reach``
    (a cheap reject before the full contact)."""
    dx, dy, c, s = relative_pose(x1, y1, c1, s1, x2, y2, c2, s2)
    o0, o1, o2, o3, _u, _v = sat_overlaps(dx, dy, c, s, hx1, hy1, hx2, hy2)
    return -min(min(o0, o1), min(o2, o3)) >= reach


@jit(inline="always")
def _facing_edge(hx, hy, ox, oy, c, s, nx, ny):
    """Side of a frame (centre (ox, oy), axes (c, s)) facing along +n: centre, unit
    direction and half-length.  A degenerate side (a point) has half-length 0."""
    nu = nx * c + ny * s
    nv = -nx * s + ny * c
    if abs(nv) >= abs(nu):
        sg = _sgn(nv)
        return ox - sg * hy * s, oy + sg * hy * c, c, s, hx
    sg = _sgn(nu)
    return ox + sg * hx * c, oy + sg * hx * s, -s, c, hy


@jit(inline="always")
def _edge_interval(ex, ey, ux, uy, h, tx, ty):
    tc = ex * tx + ey * ty
    ut = ux * tx + uy * ty
    return tc - abs(ut) * h, tc + abs(ut) * h, tc, ut


@jit(inline="always")
def _edge_at(ex, ey, ux, uy, h, tc, ut, tau):
    """Point of an edge whose tangent coordinate is tau (the centre for a point edge)."""
    if h <= 0.0 or ut == 0.0:
        return ex, ey
    sig = (tau - tc) / ut
    return ex + sig * ux, ey + sig * uy


@jit()
def _along_facing_sides(hx1, hy1, dx, dy, c, s, hx2, hy2, nx, ny, ax, ay, bx, by, d, reach, smoothing, tol):
    """Contact points on the facing sides of two disjoint frames (frame-1 coordinates).

    Along the tangent ``t`` of the contact normal ``n`` the gap between the facing sides
    is linear.  The contact sits at the centroid of the weight ``level - gap`` over the
    stretch where it is positive, ``level = d + smoothing (reach - d)``: the gap may
    exceed the smallest one ``d`` by the fraction ``smoothing`` of the contact's depth
    ``h = reach - d`` (``reach = R_c1 + R_c2``).

    - ``smoothing >= 1``: ``level = reach``, the centroid of the overlap depth (the
      ``load_centroid`` rule);
    - ``0 < smoothing < 1``: the paper's closest-point rule smoothed at the scale
      ``smoothing h``; a near-parallel pair whose gap varies by less than that along the
      sides gets a torque proportional to its angle instead of one that flips sign with
      it, and the closest points are recovered as ``smoothing -> 0``;
    - ``smoothing <= 0``: the midpoint of the stretch where the gap is within ``tol`` of
      its minimum (the plain closest-point rule).

    ``(ax, ay)``, ``(bx, by)`` are the closest points, the fallback.
    """
    tx = -ny
    ty = nx
    # side of frame 1 facing frame 2 (along -n), side of frame 2 facing frame 1 (along +n)
    e1x, e1y, u1x, u1y, h1 = _facing_edge(hx1, hy1, 0.0, 0.0, 1.0, 0.0, -nx, -ny)
    e2x, e2y, u2x, u2y, h2 = _facing_edge(hx2, hy2, dx, dy, c, s, nx, ny)
    lo1, hi1, tc1, ut1 = _edge_interval(e1x, e1y, u1x, u1y, h1, tx, ty)
    lo2, hi2, tc2, ut2 = _edge_interval(e2x, e2y, u2x, u2y, h2, tx, ty)
    lo = max(lo1, lo2)
    hi = min(hi1, hi2)
    if not (hi > lo):
        return ax, ay, bx, by
    # gap(tau) = (p1(tau) - p2(tau)) . n, linear on [lo, hi]
    p1x, p1y = _edge_at(e1x, e1y, u1x, u1y, h1, tc1, ut1, lo)
    p2x, p2y = _edge_at(e2x, e2y, u2x, u2y, h2, tc2, ut2, lo)
    glo = (p1x - p2x) * nx + (p1y - p2y) * ny
    p1x, p1y = _edge_at(e1x, e1y, u1x, u1y, h1, tc1, ut1, hi)
    p2x, p2y = _edge_at(e2x, e2y, u2x, u2y, h2, tc2, ut2, hi)
    ghi = (p1x - p2x) * nx + (p1y - p2y) * ny
    if smoothing >= 1.0:
        level = reach
    elif smoothing > 0.0:
        level = d + smoothing * (reach - d)
    else:
        level = d + tol
    wlo = level - glo  # weights: depth above level (smoothed rules) or membership (closest)
    whi = level - ghi
    if wlo <= 0.0 and whi <= 0.0:
        return ax, ay, bx, by
    # clip the stretch to where the weight is positive
    if wlo < 0.0:
        lo = lo + (hi - lo) * (-wlo) / (whi - wlo)
        wlo = 0.0
    elif whi < 0.0:
        hi = hi - (hi - lo) * (-whi) / (wlo - whi)
        whi = 0.0
    if smoothing > 0.0:
        tau = lo + (hi - lo) * (wlo + 2.0 * whi) / (3.0 * (wlo + whi))  # trapezoid centroid
    else:
        tau = 0.5 * (lo + hi)
    p1x, p1y = _edge_at(e1x, e1y, u1x, u1y, h1, tc1, ut1, tau)
    p2x, p2y = _edge_at(e2x, e2y, u2x, u2y, h2, tc2, ut2, tau)
    return p1x, p1y, p2x, p2y


@jit()
def frame_contact(x1, y1, c1, s1, hx1, hy1, x2, y2, c2, s2, hx2, hy2, reach, smoothing):
    """Contact between two inner frames.

    Frame i: centre ``(xi, yi)``, axis ``(ci, si) = (cos theta_i, sin theta_i)``,
    half-extents ``hxi`` along the axis and ``hyi`` across it (either may be zero).

    ``reach`` is the sum of the two outline radii (``R_c1 + R_c2``) and ``smoothing`` the
    contact-point rule along near-parallel facing sides of disjoint frames (see
    :func:`_along_facing_sides`): 0 the plain closest points (midpoint of the overlap
    interval for parallel flat sides), 1 the centroid of the overlap depth, in between
    the closest points smoothed at that fraction of the depth.

    Returns ``(signed_distance, p1x, p1y, p2x, p2y, nx, ny)`` in world coordinates.
    """
    # Work in frame 1's coordinates, relative to its centre.
    dx, dy, c, s = relative_pose(x1, y1, c1, s1, x2, y2, c2, s2)
    o0, o1, o2, o3, dub, dvb = sat_overlaps(dx, dy, c, s, hx1, hy1, hx2, hy2)
    omin = min(min(o0, o1), min(o2, o3))

    if omin > 0.0:
        # Penetration: reference face on the axis of least overlap, in the reference
        # frame's own coordinates; then back to frame-1 coordinates.
        if omin == o0 or omin == o1:
            qx, qy, rx, ry, nrx, nry = _penetration_points(omin == o0, hx1, hy1, dx, dy, c, s, hx2, hy2)
            p1x, p1y, p2x, p2y = rx, ry, qx, qy  # frame 1 is the reference
            nlx, nly = -nrx, -nry
        else:
            ox = -(c * dx + s * dy)  # frame 1's centre in frame 2's coordinates
            oy = -(-s * dx + c * dy)
            qx, qy, rx, ry, nrx, nry = _penetration_points(omin == o2, hx2, hy2, ox, oy, c, -s, hx1, hy1)
            # v1 = d + R(c, s) v2
            p1x, p1y = rotate(c, s, qx, qy)
            p2x, p2y = rotate(c, s, rx, ry)
            p1x, p1y, p2x, p2y = p1x + dx, p1y + dy, p2x + dx, p2y + dy
            nlx, nly = rotate(c, s, nrx, nry)
        sd = -omin
    else:
        # Disjoint (or touching): minimum over the vertex candidates.
        best = np.inf
        kb = 0
        for k in range(8):
            d2, ax, ay, bx, by = _candidate(k, hx1, hy1, dx, dy, c, s, hx2, hy2)
            if d2 < best:
                best = d2
                kb = k
        d = np.sqrt(best)
        d2, ax, ay, bx, by = _candidate(kb, hx1, hy1, dx, dy, c, s, hx2, hy2)
        scale = max(max(hx1, hy1), max(hx2, hy2)) + d
        if d > 1e-14 * scale:
            nlx = (ax - bx) / d
            nly = (ay - by) / d
        else:
            # touching frames: the normal is the separating axis of least overlap
            if omin == o0:
                nlx, nly = -_sgn(dx), 0.0
            elif omin == o1:
                nlx, nly = 0.0, -_sgn(dy)
            elif omin == o2:
                nlx, nly = -_sgn(dub) * c, -_sgn(dub) * s
            else:
                nlx, nly = _sgn(dvb) * s, -_sgn(dvb) * c
        p1x, p1y, p2x, p2y = _along_facing_sides(
            hx1, hy1, dx, dy, c, s, hx2, hy2, nlx, nly, ax, ay, bx, by, d, reach, smoothing, TIE_TOLERANCE * scale
        )
        sd = d

    # frame-1 coordinates -> world
    P1x, P1y = rotate(c1, s1, p1x, p1y)
    P2x, P2y = rotate(c1, s1, p2x, p2y)
    Nx, Ny = rotate(c1, s1, nlx, nly)
    return sd, x1 + P1x, y1 + P1y, x1 + P2x, y1 + P2y, Nx, Ny


@jit(inline="always")
def frame_half_extents(length, width, corner_radius):
    """Half-extents of the inner frame (clipped at zero against rounding)."""
    hx = 0.5 * length - corner_radius
    hy = 0.5 * width - corner_radius
    return max(hx, 0.0), max(hy, 0.0)


CONTACT_POINT_RULES = ("closest", "load_centroid")


def rounded_rect_contact(r1, r2, rule="closest", smoothing=0.0):
    """Contact of two rounded rectangles ``r = (cx, cy, theta, L, W, R_c)``.

    Returns ``(signed_distance, p1, p2)``: the distance between the inner frames (minus
    the penetration depth when they intersect) and the contact points on frame 1 and
    frame 2 that the force uses.  ``p1 - p2`` is parallel to the normal (from 2 to 1,
    :func:`rounded_rect_contact_normal`); with ``rule="closest"`` and no smoothing (or
    whenever the contact is a clear point contact) ``p1 - p2 = signed_distance * normal``.
    ``rule="load_centroid"`` places the points at the centroid of the overlap depth along
    near-parallel facing sides (the midpoint for exactly parallel ones); ``smoothing``
    smooths the closest-point rule (see :func:`contact_smoothing`).
    """
    sd, p1x, p1y, p2x, p2y, _, _ = _contact_tuple(r1, r2, rule, smoothing)
    return sd, np.array([p1x, p1y]), np.array([p2x, p2y])


def rounded_rect_contact_normal(r1, r2):
    """Unit normal from frame 2 to frame 1 (direction of the force on 1)."""
    out = _contact_tuple(r1, r2, "closest", 0.0)
    return np.array([out[5], out[6]])


def contact_smoothing(rule, smoothing=0.0):
    """The ``smoothing`` argument of :func:`frame_contact` for a contact-point rule.

    ``closest`` with ``smoothing`` in [0, 1): the closest points (0, the paper's rule) or
    the centroid of the part of the contact within ``smoothing`` times its depth of the
    smallest gap; ``load_centroid`` is the member ``smoothing = 1`` of that family and
    takes no extra smoothing."""
    if rule not in CONTACT_POINT_RULES:
        raise ValueError(f"contact point rule {rule!r}; allowed: {', '.join(CONTACT_POINT_RULES)}")
    smoothing = float(smoothing)
    if rule == "load_centroid":
        if smoothing != 0.0:
            raise ValueError("rod_contact_smoothing applies to rod_contact_point = closest; "
                             "load_centroid is its member smoothing = 1 (set rod_contact_smoothing: 0)")
        return 1.0
    if not 0.0 <= smoothing < 1.0:
        raise ValueError(f"rod_contact_smoothing = {smoothing!r}: allowed values are 0 <= smoothing < 1 "
                         "(0: the paper's closest points; 1 would be rod_contact_point = load_centroid)")
    return smoothing


def _contact_tuple(r1, r2, rule, smoothing):
    x1, y1, t1, L1, W1, R1 = (float(v) for v in r1)
    x2, y2, t2, L2, W2, R2 = (float(v) for v in r2)
    hx1, hy1 = frame_half_extents(L1, W1, R1)
    hx2, hy2 = frame_half_extents(L2, W2, R2)
    return frame_contact(
        x1, y1, np.cos(t1), np.sin(t1), hx1, hy1, x2, y2, np.cos(t2), np.sin(t2), hx2, hy2,
        R1 + R2, contact_smoothing(rule, smoothing),
    )
