"""Rounded-rectangle contacts against shapely polygons and Minkowski differences."""

import numpy as np
import pytest
import shapely
from shapely.geometry import LineString, MultiPoint, Point, Polygon

from proliferate.contacts import rod_contact_force, rounded_rect_contact, rounded_rect_contact_normal


def frame_vertices(r):
    cx, cy, t, L, W, R = r
    hx, hy = max(L / 2 - R, 0.0), max(W / 2 - R, 0.0)
    u = np.array([np.cos(t), np.sin(t)])
    v = np.array([-np.sin(t), np.cos(t)])
    c = np.array([cx, cy])
    return np.array([c + sx * hx * u + sy * hy * v for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1))])


def frame_geometry(r):
    v = frame_vertices(r)
    hx, hy = max(r[3] / 2 - r[5], 0.0), max(r[4] / 2 - r[5], 0.0)
    if hx > 0 and hy > 0:
        return Polygon(v)
    if hx > 0 or hy > 0:
        return LineString([v[0], v[2]])
    return Point(v[0])


def random_rod(rng, kind, centre=(0.0, 0.0)):
    a_d = {"prolate": rng.uniform(2.0, 6.0), "oblate": rng.uniform(0.25, 1.2), "round": rng.uniform(1.2, 2.0)}[kind]
    W = np.sqrt(2 / a_d)
    R = min(1.0, a_d / 2) * W / 2
    g = rng.uniform(0, 1)
    L = (1 + g) * a_d * W / 2
    return (centre[0], centre[1], rng.uniform(0, 2 * np.pi), L, W, R)


def random_pairs(n, seed, spread=1.0):
    rng = np.random.default_rng(seed)
    out = []
    kinds = ["prolate", "oblate", "round"]
    for _ in range(n):
        k1, k2 = rng.choice(kinds, 2)
        r1 = random_rod(rng, k1)
        c2 = rng.uniform(-spread, spread, 2) * (max(r1[3], r1[4]))
        out.append((r1, random_rod(rng, k2, centre=c2)))
    return out


def reference_signed_distance(r1, r2):
    """Distance of the frames, or minus the depth of the Minkowski difference hull."""
    a, b = frame_vertices(r1), frame_vertices(r2)
    hull = MultiPoint([p - q for p in a for q in b]).convex_hull
    origin = Point(0.0, 0.0)
    if hull.geom_type == "Polygon" and hull.contains(origin):
        return -hull.exterior.distance(origin)
    return hull.distance(origin)


def test_signed_distance_and_points_match_shapely():
    n_pen = n_dis = 0
    for r1, r2 in random_pairs(400, seed=1):
        sd, p1, p2 = rounded_rect_contact(r1, r2, rule="closest")
        n = rounded_rect_contact_normal(r1, r2)
        ref = reference_signed_distance(r1, r2)
        assert abs(sd - ref) < 1e-12, (r1, r2, sd, ref)
        f1, f2 = frame_geometry(r1), frame_geometry(r2)
        if sd > 0:
            n_dis += 1
            assert abs(sd - f1.distance(f2)) < 1e-12
            assert np.hypot(*(p1 - p2)) == pytest.approx(sd, abs=1e-12)
            assert f1.distance(Point(p1)) < 1e-12 and f2.distance(Point(p2)) < 1e-12
        else:
            n_pen += 1
            # the incident point lies on its frame; the other sits |sd| deeper along n
            assert min(f1.distance(Point(p1)), f2.distance(Point(p2))) < 1e-12
        assert np.allclose(p1 - p2, sd * n, atol=1e-12)
        assert abs(np.hypot(*n) - 1) < 1e-14
    assert n_pen > 20 and n_dis > 20  # both branches exercised


def test_outlines_touch_exactly_when_distance_below_two_radii():
    """Against the buffered outlines (fine polygons); the band is the polygon error."""
    res = 256
    for r1, r2 in random_pairs(300, seed=2, spread=0.8):
        sd, _p1, _p2 = rounded_rect_contact(r1, r2)
        R1, R2 = r1[5], r2[5]
        band = (R1 + R2) * (1 - np.cos(np.pi / 2 / res)) * 2
        o1 = frame_geometry(r1).buffer(R1, quad_segs=res)
        o2 = frame_geometry(r2).buffer(R2, quad_segs=res)
        gap = o1.distance(o2)
        if sd > R1 + R2:
            assert gap == pytest.approx(sd - R1 - R2, abs=band + 1e-12)
        elif sd < R1 + R2 - band:
            assert o1.intersects(o2) and o1.intersection(o2).area > 0


def test_parallel_flat_sides_use_the_midpoint_of_the_overlap():
    rng = np.random.default_rng(3)
    for _ in range(100):
        kind = rng.choice(["prolate", "oblate"])
        r1 = random_rod(rng, kind)
        t = r1[2] + rng.choice([0.0, np.pi, np.pi / 2])  # parallel frames (any flat side)
        other = random_rod(rng, kind)
        u = np.array([np.cos(r1[2]), np.sin(r1[2])])
        v = np.array([-u[1], u[0]])
        gap = rng.uniform(0.05, 0.5)
        hx1 = max(r1[3] / 2 - r1[5], 0)
        hy1 = max(r1[4] / 2 - r1[5], 0)
        hx2 = max(other[3] / 2 - other[5], 0)
        hy2 = max(other[4] / 2 - other[5], 0)
        turned = t not in (r1[2], r1[2] + np.pi)
        hs, ext = (hx2, hy2) if turned else (hy2, hx2)
        # shift along the side so that the facing sides still overlap
        along = rng.uniform(-0.9, 0.9) * (hx1 + ext)
        c2 = along * u + (hy1 + hs + gap) * v
        r2 = (c2[0], c2[1], t) + other[3:]
        sd, p1, p2 = rounded_rect_contact(r1, r2)
        assert sd == pytest.approx(gap, abs=1e-12)
        assert np.allclose(rounded_rect_contact(r1, r2, rule="closest")[1], p1, atol=1e-12)
        # overlap interval of the two facing sides, along u
        a = frame_vertices(r1) @ u
        b = frame_vertices(r2) @ u
        lo, hi = max(a.min(), b.min()), min(a.max(), b.max())
        assert p1 @ u == pytest.approx(0.5 * (lo + hi), abs=1e-12)
        assert p2 @ u == pytest.approx(0.5 * (lo + hi), abs=1e-12)
        # the force is normal to the sides (along v) at the midpoint, so the torque about
        # each centre is the lever of the midpoint along u times the force
        f, t1, t2, c, h = rod_contact_force(r1, r2, 10.0)
        R1, R2 = r1[5], r2[5]
        reach = R1 + R2
        hertz = 0.5 * 10.0 * np.sqrt(R1 * R2 / reach) * (reach - gap) ** 1.5 if gap < reach else 0.0
        assert f @ v == pytest.approx(-hertz, rel=1e-12, abs=1e-300)  # r2 sits on the +v side
        assert abs(f @ u) <= 1e-12 * hertz
        mid = 0.5 * (lo + hi)
        assert t1 == pytest.approx((mid - np.array(r1[:2]) @ u) * (f @ v), rel=1e-9, abs=1e-12 * hertz)
        assert t2 == pytest.approx(-(mid - c2 @ u) * (f @ v), rel=1e-9, abs=1e-12 * hertz)


def test_centred_parallel_rods_feel_no_torque():
    """Equal rods side by side, centres on one normal: the midpoint is on both axes."""
    for a_d in (0.5, 1.5, 4.0):
        W = np.sqrt(2 / a_d)
        R = min(1.0, a_d / 2) * W / 2
        L = 1.4 * a_d * W / 2
        for theta in (0.0, 0.3, 2.0):
            u = np.array([np.cos(theta), np.sin(theta)])
            vv = np.array([-u[1], u[0]])
            c2 = 0.97 * W * vv
            f, t1, t2, _c, h = rod_contact_force((0.0, 0.0, theta, L, W, R), (c2[0], c2[1], theta, L, W, R), 10.0)
            assert h > 0 and abs(t1) < 1e-12 * np.hypot(*f) and abs(t2) < 1e-12 * np.hypot(*f)


def test_parallel_penetrating_flat_sides_use_the_midpoint():
    W, L, R = 2.0, 1.0, 0.25  # oblate frame: half-extents 0.25 x 0.75
    r1 = (0.0, 0.0, 0.0, L, W, R)
    r2 = (0.3, 1.4, 0.0, L, W, R)  # frames overlap by 0.1 across, shifted by 0.3 along
    sd, p1, p2 = rounded_rect_contact(r1, r2)
    assert sd == pytest.approx(-0.1, abs=1e-14)
    # overlap interval along x: [0.05, 0.25] -> midpoint 0.15
    assert p1[0] == pytest.approx(0.15) and p2[0] == pytest.approx(0.15)


def test_swap_translation_rotation_invariance():
    rng = np.random.default_rng(4)
    for r1, r2 in random_pairs(200, seed=5):
        sd, p1, p2 = rounded_rect_contact(r1, r2)
        sds, q2, q1 = rounded_rect_contact(r2, r1)
        d, nrm = p1 - p2, rounded_rect_contact_normal(r1, r2)
        assert np.allclose(d[0] * nrm[1] - d[1] * nrm[0], 0, atol=1e-12)  # parallel
        assert sds == pytest.approx(sd, abs=1e-12)
        if sd > 1e-9:  # closest points are unique (or the midpoint rule) when disjoint
            assert np.allclose(q1, p1, atol=1e-9) and np.allclose(q2, p2, atol=1e-9)
        shift = rng.uniform(-1e3, 1e3, 2)
        s1 = (r1[0] + shift[0], r1[1] + shift[1]) + r1[2:]
        s2 = (r2[0] + shift[0], r2[1] + shift[1]) + r2[2:]
        sdt, t1, t2 = rounded_rect_contact(s1, s2)
        assert sdt == pytest.approx(sd, abs=1e-10)
        assert np.allclose(t1 - shift, p1, atol=1e-9)
        phi = rng.uniform(0, 2 * np.pi)
        Rm = np.array([[np.cos(phi), -np.sin(phi)], [np.sin(phi), np.cos(phi)]])
        q = lambda r: tuple(Rm @ r[:2]) + (r[2] + phi,) + r[3:]
        sdr, u1, u2 = rounded_rect_contact(q(r1), q(r2))
        assert sdr == pytest.approx(sd, abs=1e-12)
        if sd > 1e-9:
            assert np.allclose(u1, Rm @ p1, atol=1e-9)


def test_force_law_newton_and_torque_balance():
    Y = 50.0
    cross = lambda a, b: a[0] * b[1] - a[1] * b[0]
    touched = 0
    for r1, r2 in random_pairs(300, seed=6, spread=0.7):
        f, t1, t2, c, h = rod_contact_force(r1, r2, Y)
        g, s2, s1, c2, h2 = rod_contact_force(r2, r1, Y)
        sd, _, _ = rounded_rect_contact(r1, r2)
        R = r1[5]
        if sd < R + r2[5]:
            touched += 1
            hh = R + r2[5] - sd
            reff = R * r2[5] / (R + r2[5])
            assert np.hypot(*f) == pytest.approx(0.5 * Y * np.sqrt(reff) * hh**1.5, rel=1e-12)
            assert h == pytest.approx(hh)
        else:
            assert not f.any() and t1 == 0 and t2 == 0
        assert np.allclose(f, -g, atol=1e-10) and t1 == pytest.approx(s1, abs=1e-10) and t2 == pytest.approx(s2, abs=1e-10)
        total = t1 + t2 + cross(r1[:2], f) + cross(r2[:2], -f)
        assert abs(total) < 1e-10
    assert touched > 50


def test_equal_radii_reduce_to_the_papers_law():
    W = 1.0
    R = 0.5
    r1 = (0.0, 0.0, 0.0, 3.0, W, R)
    r2 = (0.0, 0.9, 0.0, 3.0, W, R)
    f, *_ = rod_contact_force(r1, r2, 7.0)
    # F = (Y/2) sqrt(R_c/2) (2 R_c - |delta|)^{3/2}
    assert f[1] == pytest.approx(-(7.0 / 2) * np.sqrt(R / 2) * (2 * R - 0.9) ** 1.5, rel=1e-14)
    assert f[0] == 0.0


def test_daughters_of_a_spherocylinder_touch_without_force():
    a_d = 4.0
    W = np.sqrt(2 / a_d)
    R = W / 2
    L_div = a_d * W
    for theta in np.linspace(0, np.pi, 7):
        n = np.array([np.cos(theta), np.sin(theta)])
        c = np.array([12.3, -4.5])
        d1 = tuple(c + L_div / 4 * n) + (theta, L_div / 2, W, R)
        d2 = tuple(c - L_div / 4 * n) + (theta, L_div / 2, W, R)
        f, t1, t2, _c, h = rod_contact_force(d1, d2, 1e4)
        assert np.hypot(*f) < 1e-12 and abs(t1) < 1e-12


def _depth_centroid(r1, r2, normal, level, samples=6001):
    """Centroid, along the tangent of ``normal``, of the weight ``level - gap`` between
    the two frames, by quadrature over lines along the normal (shapely): the
    load-centroid rule (``level = R_c1 + R_c2``) and the smoothed closest rule (``level
    = d + smoothing (R_c1 + R_c2 - d)``) computed without the kernel."""
    n = np.asarray(normal)
    t = np.array([-n[1], n[0]])
    f1, f2 = frame_geometry(r1), frame_geometry(r2)
    pts = np.vstack([frame_vertices(r1), frame_vertices(r2)])
    taus = np.linspace((pts @ t).min(), (pts @ t).max(), samples)
    far = 10.0 * (np.abs(pts).max() + 1.0)
    w = np.zeros(samples)
    for k, tau in enumerate(taus):
        line = LineString([tau * t - far * n, tau * t + far * n])
        a, b = f1.intersection(line), f2.intersection(line)
        if a.is_empty or b.is_empty:
            continue
        gap = (np.asarray(shapely.get_coordinates(a)) @ n).min() - (np.asarray(shapely.get_coordinates(b)) @ n).max()
        w[k] = max(level - gap, 0.0)
    return float(np.sum(taus * w) / np.sum(w))


SMOOTHED_RULES = [("load_centroid", 0.0), ("closest", 0.5), ("closest", 0.05)]


@pytest.mark.parametrize("rule,smoothing", SMOOTHED_RULES)
@pytest.mark.parametrize("kind", ["prolate", "oblate"])
def test_smoothed_rules_put_the_force_at_the_centroid_of_their_weight(kind, rule, smoothing):
    """Near-parallel rods side by side: the contact point of the load-centroid rule and
    of the smoothed closest rule is the centroid of their weight by the quadrature
    above; the signed distance is shapely's frame distance.  Spherocylinder frames are
    segments, so the two agree to quadrature error; rectangular frames add slivers of
    width ~ angle * W at the corners."""
    rng = np.random.default_rng(8)
    checked = 0
    for _ in range(20):
        r1 = random_rod(rng, kind)
        tilt = 10.0 ** rng.uniform(-3, -1.5) * rng.choice([-1, 1])
        other = random_rod(rng, kind)
        u = np.array([np.cos(r1[2]), np.sin(r1[2])])
        v = np.array([-u[1], u[0]])
        hy1, hy2 = max(r1[4] / 2 - r1[5], 0), max(other[4] / 2 - other[5], 0)
        hx = min(r1[3] / 2 - r1[5], other[3] / 2 - other[5])
        if hx < 0.05:
            continue  # no flat side along the axis to lie against
        along = rng.uniform(-0.4, 0.4) * hx  # the facing sides overlap over most of their length
        c2 = along * u + (hy1 + hy2 + rng.uniform(0.2, 0.9) * 2 * r1[5]) * v
        r2 = (c2[0], c2[1], r1[2] + tilt) + other[3:]
        sd, p1, p2 = rounded_rect_contact(r1, r2, rule=rule, smoothing=smoothing)
        assert sd == pytest.approx(frame_geometry(r1).distance(frame_geometry(r2)), abs=1e-12)
        reach = r1[5] + r2[5]
        if not 0 < sd < reach:
            continue
        n = rounded_rect_contact_normal(r1, r2)
        t = np.array([-n[1], n[0]])
        level = reach if rule == "load_centroid" else sd + smoothing * (reach - sd)
        ref = _depth_centroid(r1, r2, n, level)
        closest = rounded_rect_contact(r1, r2, rule="closest")[1] @ t
        assert abs(ref - closest) > 10 * 2e-4 * r1[3]  # the weight spreads: the rules differ here
        tol = 2e-4 * r1[3] + (0.0 if kind == "prolate" else 4 * abs(tilt) * r1[4])
        assert p1 @ t == pytest.approx(ref, abs=tol) and p2 @ t == pytest.approx(ref, abs=tol)
        checked += 1
    assert checked >= 8


def test_load_centroid_and_closest_points_agree_for_crossed_rods():
    """Rods crossing at a clear angle touch in a short stretch around the closest point,
    so both rules give nearly the same contact point, and the same signed distance."""
    agree = 0
    for r1, r2 in random_pairs(400, seed=8, spread=0.8):
        sd, p1, p2 = rounded_rect_contact(r1, r2, rule="closest")
        if not (0 < sd < r1[5] + r2[5]):
            continue
        dt = (r1[2] - r2[2]) % (np.pi / 2)
        if min(dt, np.pi / 2 - dt) < 0.3:
            continue
        sdc, c1, c2 = rounded_rect_contact(r1, r2)
        assert sdc == pytest.approx(frame_geometry(r1).distance(frame_geometry(r2)), abs=1e-12)
        reach = r1[5] + r2[5]
        assert np.hypot(*(c1 - p1)) <= (reach - sd) / np.tan(0.3) + 1e-12
        agree += 1
    assert agree > 30


def test_load_centroid_torque_is_continuous_through_parallel():
    """Two prolate rods side by side, rotated by a small angle: with the closest-point
    rule the torque jumps to a finite value for any angle; the centroid rule gives a
    torque that vanishes linearly with the angle."""
    a_d = 4.0
    W = np.sqrt(2 / a_d)
    R = W / 2
    L = 1.5 * a_d * W / 2
    r1 = (0.0, 0.0, 0.0, L, W, R)
    torques = {}
    for rule in ("closest", "load_centroid"):
        out = []
        for eps in (1e-9, 1e-7, 1e-6):
            r2 = (0.0, W * 0.97, eps, L, W, R)
            _f, t1, _t2, _c, _h = rod_contact_force(r1, r2, 100.0, rule=rule)
            out.append(t1)
        torques[rule] = out
    closest, centroid = torques["closest"], torques["load_centroid"]
    assert abs(closest[0]) > 1e-3  # the chattering torque: finite at 1e-9 rad
    assert abs(closest[0]) == pytest.approx(abs(closest[2]), rel=1e-3)  # no decay with the angle
    # linear in the angle (to first order; the overlap itself changes by ~l * angle)
    assert centroid[1] / centroid[0] == pytest.approx(1e2, rel=1e-3)
    assert centroid[2] / centroid[1] == pytest.approx(10, rel=1e-3)
    assert abs(centroid[2]) < 1e-3 * abs(closest[2])


def _side_by_side(phi, offset=0.2, gap=0.97):
    """Two pressed prolate rods (W = 1, R_c = 1/2, frames of length 3), the second
    shifted by ``offset`` along the axis and rotated by ``phi``: the facing sides
    overlap over 3 - offset, at a depth 1 - gap."""
    return (0.0, 0.0, 0.0, 4.0, 1.0, 0.5), (offset, gap, phi, 4.0, 1.0, 0.5)


@pytest.mark.parametrize("smoothing", [0.5, 0.1, 0.01])
def test_smoothed_closest_torque_has_the_analytic_slope(smoothing):
    """The weight ``smoothing h - phi tau`` is linear along the overlap stretch of length
    l, so the contact point moves off its middle by ``-phi l^2 / (6 (2 smoothing h -
    phi l))``: the torque is continuous through parallel, with slope ``F l^2 / (12
    smoothing h)`` on the first rod (turning it towards the second; the second feels
    the opposite, restoring torque), where the unsmoothed rule jumps by about
    ``F l / 2``."""
    l, h = 3.0 - 0.2, 1.0 - 0.97
    phi = 1e-4 * smoothing * h / l  # deep inside the linear stretch
    f, t_plus, _t2, _c, depth = rod_contact_force(*_side_by_side(phi), 1.0, smoothing=smoothing)
    t_minus = rod_contact_force(*_side_by_side(-phi), 1.0, smoothing=smoothing)[1]
    assert depth == pytest.approx(h, abs=2 * phi)  # a rotated end dips by 1.5 |phi|
    slope = (t_plus - t_minus) / (2 * phi)
    expected = np.hypot(*f) * l**2 / (12 * smoothing * h)
    # the other first-order terms: the normal and the tangent tilt by up to phi, with
    # lever arms below W = 1 (the contact sits W/2 off rod 1's axis): relative size
    # up to 2 W / (l^2 / (12 smoothing h))
    assert slope == pytest.approx(expected, rel=1e-3 + 24 * smoothing * h / l**2)
    jump = rod_contact_force(*_side_by_side(phi), 1.0)[1] - rod_contact_force(*_side_by_side(-phi), 1.0)[1]
    assert abs(jump) > 0.3 * np.hypot(*f) * l  # what the smoothing removes


def test_smoothing_recovers_the_closest_points_and_the_load_centroid():
    """The family's two ends: as ``smoothing -> 0`` a tilted pair's contact point goes
    to the unsmoothed closest point (the weight's stretch shrinks like ``smoothing``);
    as ``smoothing -> 1`` it goes to the load centroid."""
    r1, r2 = _side_by_side(0.003)
    closest = rounded_rect_contact(r1, r2, rule="closest")[1]
    moves = [np.hypot(*(rounded_rect_contact(r1, r2, smoothing=k)[1] - closest)) for k in (1e-2, 1e-3, 1e-4)]
    assert moves[0] > 1e-4 and moves[1] / moves[0] == pytest.approx(0.1, rel=0.02)
    assert moves[2] / moves[1] == pytest.approx(0.1, rel=0.02)
    centroid = rounded_rect_contact(r1, r2, rule="load_centroid")[1]
    near = rounded_rect_contact(r1, r2, smoothing=0.999)[1]
    assert 0 < np.hypot(*(near - centroid)) < 1e-3 * np.hypot(*(closest - centroid))


def test_smoothed_closest_rule_is_invariant_and_obeys_newton():
    """Near-parallel pressed pairs (where the smoothing acts): swapping the pair,
    translating and rotating the scene leave the contact unchanged; the forces are equal
    and opposite and the torques balance about the origin."""
    rng = np.random.default_rng(12)
    cross = lambda a, b: a[0] * b[1] - a[1] * b[0]
    for _ in range(40):
        r1, r2 = _side_by_side(rng.uniform(-0.02, 0.02), offset=rng.uniform(-1, 1), gap=rng.uniform(0.9, 0.99))
        k = rng.uniform(0.01, 0.9)
        f, t1, t2, c, h = rod_contact_force(r1, r2, 50.0, smoothing=k)
        g, s2, s1, c2, _h = rod_contact_force(r2, r1, 50.0, smoothing=k)
        assert np.allclose(f, -g, atol=1e-10) and np.allclose(c, c2, atol=1e-9)
        assert t1 == pytest.approx(s1, abs=1e-9) and t2 == pytest.approx(s2, abs=1e-9)
        assert abs(t1 + t2 + cross(r1[:2], f) + cross(r2[:2], -f)) < 1e-9
        shift, phi = rng.uniform(-1e2, 1e2, 2), rng.uniform(0, 2 * np.pi)
        Rm = np.array([[np.cos(phi), -np.sin(phi)], [np.sin(phi), np.cos(phi)]])
        move = lambda r: tuple(Rm @ r[:2] + shift) + (r[2] + phi,) + r[3:]
        fm, tm1, tm2, cm, hm = rod_contact_force(move(r1), move(r2), 50.0, smoothing=k)
        assert np.allclose(fm, Rm @ f, atol=1e-8) and np.allclose(cm, Rm @ c + shift, atol=1e-8)
        assert tm1 == pytest.approx(t1, abs=1e-8) and hm == pytest.approx(h, abs=1e-10)
