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

# Two candidate contacts whose distances differ by less than this (relative to the
# particle size) are the same contact: flat sides within ~1e-10 rad of parallel.
TIE_TOLERANCE = 1e-10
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


@jit()
def frame_contact(x1, y1, c1, s1, hx1, hy1, x2, y2, c2, s2, hx2, hy2):
    """Contact between two inner frames.

    Frame i: centre ``(xi, yi)``, axis ``(ci, si) = (cos theta_i, sin theta_i)``,
    half-extents ``hxi`` along the axis and ``hyi`` across it (either may be zero).

    Returns ``(signed_distance, p1x, p1y, p2x, p2y, nx, ny)`` in world coordinates.
    """
    # Work in frame 1's coordinates, relative to its centre (keeps far-from-origin
    # coordinates from costing precision).
    wx = x2 - x1
    wy = y2 - y1
    dx = c1 * wx + s1 * wy
    dy = -s1 * wx + c1 * wy
    c = c1 * c2 + s1 * s2  # cos(theta2 - theta1)
    s = c1 * s2 - s1 * c2  # sin(theta2 - theta1)
    ac = abs(c)
    as_ = abs(s)

    # Separating-axis test on the four edge normals: overlap along each axis.
    o0 = hx1 + hx2 * ac + hy2 * as_ - abs(dx)
    o1 = hy1 + hx2 * as_ + hy2 * ac - abs(dy)
    dub = dx * c + dy * s
    dvb = -dx * s + dy * c
    o2 = hx2 + hx1 * ac + hy1 * as_ - abs(dub)
    o3 = hy2 + hx1 * as_ + hy1 * ac - abs(dvb)
    omin = min(min(o0, o1), min(o2, o3))

    if omin > 0.0:
        # Penetration: reference face on the axis of least overlap.
        if omin == o0 or omin == o1:
            # reference frame 1; normal from 1 towards 2
            if omin == o0:
                nrx, nry, ext = _sgn(dx), 0.0, hy1
                face = hx1
            else:
                nrx, nry, ext = 0.0, _sgn(dy), hx1
                face = hy1
            qx, qy = _incident_point(nrx, nry, ext, dx, dy, c, s, hx2, hy2)
            # point on the reference face plane straight above the incident point
            off = face - (qx * nrx + qy * nry)
            rx = qx + off * nrx
            ry = qy + off * nry
            p1x, p1y, p2x, p2y = rx, ry, qx, qy
            nlx, nly = -nrx, -nry
        else:
            # reference frame 2: express frame 1 in frame 2's coordinates
            ox = -(c * dx + s * dy)
            oy = -(-s * dx + c * dy)
            if omin == o2:
                nrx, nry, ext = _sgn(ox), 0.0, hy2
                face = hx2
            else:
                nrx, nry, ext = 0.0, _sgn(oy), hx2
                face = hy2
            qx, qy = _incident_point(nrx, nry, ext, ox, oy, c, -s, hx1, hy1)
            off = face - (qx * nrx + qy * nry)
            rx = qx + off * nrx
            ry = qy + off * nry
            # back to frame-1 coordinates: v1 = d + R(c, s) v2
            p1x = dx + c * qx - s * qy
            p1y = dy + s * qx + c * qy
            p2x = dx + c * rx - s * ry
            p2y = dy + s * rx + c * ry
            nlx = c * nrx - s * nry
            nly = s * nrx + c * nry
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
        # The closest pairs form a segment along the tangent; take its midpoint.
        tx = -nly
        ty = nlx
        tol = TIE_TOLERANCE * scale
        tmin = np.inf
        tmax = -np.inf
        lo_ax = lo_ay = lo_bx = lo_by = 0.0
        hi_ax = hi_ay = hi_bx = hi_by = 0.0
        for k in range(8):
            d2k, axk, ayk, bxk, byk = _candidate(k, hx1, hy1, dx, dy, c, s, hx2, hy2)
            if np.sqrt(d2k) <= d + tol:
                tk = axk * tx + ayk * ty
                if tk < tmin:
                    tmin = tk
                    lo_ax, lo_ay, lo_bx, lo_by = axk, ayk, bxk, byk
                if tk > tmax:
                    tmax = tk
                    hi_ax, hi_ay, hi_bx, hi_by = axk, ayk, bxk, byk
        p1x = 0.5 * (lo_ax + hi_ax)
        p1y = 0.5 * (lo_ay + hi_ay)
        p2x = 0.5 * (lo_bx + hi_bx)
        p2y = 0.5 * (lo_by + hi_by)
        sd = d

    # frame-1 coordinates -> world
    P1x = x1 + c1 * p1x - s1 * p1y
    P1y = y1 + s1 * p1x + c1 * p1y
    P2x = x1 + c1 * p2x - s1 * p2y
    P2y = y1 + s1 * p2x + c1 * p2y
    Nx = c1 * nlx - s1 * nly
    Ny = s1 * nlx + c1 * nly
    return sd, P1x, P1y, P2x, P2y, Nx, Ny


@jit(inline="always")
def frame_half_extents(length, width, corner_radius):
    """Half-extents of the inner frame (clipped at zero against rounding)."""
    hx = 0.5 * length - corner_radius
    hy = 0.5 * width - corner_radius
    return max(hx, 0.0), max(hy, 0.0)


def rounded_rect_contact(r1, r2):
    """Contact of two rounded rectangles ``r = (cx, cy, theta, L, W, R_c)``.

    Returns ``(signed_distance, p1, p2)``: the distance between the inner frames (minus
    the penetration depth when they intersect) and the contact points on frame 1 and
    frame 2 that the force uses.  ``p1 - p2 = signed_distance * normal`` with
    ``normal`` pointing from 2 to 1; see :func:`rounded_rect_contact_normal`.
    """
    sd, p1x, p1y, p2x, p2y, _, _ = _contact_tuple(r1, r2)
    return sd, np.array([p1x, p1y]), np.array([p2x, p2y])


def rounded_rect_contact_normal(r1, r2):
    """Unit normal from frame 2 to frame 1 (direction of the force on 1)."""
    out = _contact_tuple(r1, r2)
    return np.array([out[5], out[6]])


def _contact_tuple(r1, r2):
    x1, y1, t1, L1, W1, R1 = (float(v) for v in r1)
    x2, y2, t2, L2, W2, R2 = (float(v) for v in r2)
    hx1, hy1 = frame_half_extents(L1, W1, R1)
    hx2, hy2 = frame_half_extents(L2, W2, R2)
    return frame_contact(
        x1, y1, np.cos(t1), np.sin(t1), hx1, hy1, x2, y2, np.cos(t2), np.sin(t2), hx2, hy2
    )
