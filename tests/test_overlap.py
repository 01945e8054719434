"""Overlap depths of a frame (``analysis.overlap``) against shapely polygons, and the
per-run overlap study."""

import numpy as np
import pytest
import shapely
import shapely.affinity
from shapely.geometry import LineString, Point, Polygon

from proliferate.analysis.overlap import frame_overlaps
from proliferate.shapes import PAIR_CONTACT, shape as shape_of


def _ellipse(x, y, th, L, W, n=4096):
    t = np.linspace(0, 2 * np.pi, n, endpoint=False)
    px, py = 0.5 * L * np.cos(t), 0.5 * W * np.sin(t)
    c, s = np.cos(th), np.sin(th)
    return Polygon(np.column_stack([x + c * px - s * py, y + s * px + c * py]))


def _rod_frame(x, y, th, L, W, rc):
    hx, hy = max(L / 2 - rc, 0.0), max(W / 2 - rc, 0.0)
    c, s = np.cos(th), np.sin(th)
    corners = [(x + sx * hx * c - sy * hy * s, y + sx * hx * s + sy * hy * c) for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
    if hx > 0 and hy > 0:
        return Polygon(corners)
    return LineString([corners[0], corners[2]]) if hx + hy > 0 else Point(x, y)


def _random_pairs(rng, shape, a_d, n_pairs, depth_fraction):
    """Pairs of particles of random lengths, angles and offsets, pushed together until
    they overlap by about ``depth_fraction`` of W (bisection on the polygon distance)."""
    W, rc = shape_of(shape).sizes(a_d)
    out = []
    for _ in range(n_pairs):
        L = (1 + rng.uniform(0, 1, 2)) * a_d * W / 2
        th = rng.uniform(0, np.pi, 2)
        phi = rng.uniform(0, 2 * np.pi)
        far = L.max() + W
        poly = (lambda d: [_ellipse(0, 0, th[0], L[0], W), _ellipse(d * np.cos(phi), d * np.sin(phi), th[1], L[1], W)]) if shape == "ellipse" else \
               (lambda d: [_rod_frame(0, 0, th[0], L[0], W, rc).buffer(rc, quad_segs=256),
                           _rod_frame(d * np.cos(phi), d * np.sin(phi), th[1], L[1], W, rc).buffer(rc, quad_segs=256)])
        lo, hi = 0.0, far  # distance of centres: lo overlaps, hi apart
        for _ in range(40):  # find the touching distance
            mid = 0.5 * (lo + hi)
            a, b = poly(mid)
            lo, hi = (mid, hi) if a.intersects(b) else (lo, mid)
        d = hi - depth_fraction * W * rng.uniform(0.3, 1.0)
        out.append((np.array([0.0, d * np.cos(phi)]), np.array([0.0, d * np.sin(phi)]), th, L))
    return out


def test_ellipse_lens_depth_matches_polygon_lens_area():
    """1.5 A / |c| with A the shapely intersection area of 4096-gon ellipses: the
    segment areas are exact, so the lens area agrees to the polygons' error."""
    rng = np.random.default_rng(3)
    W, _ = shape_of("ellipse").sizes(2.0)
    checked = 0
    for x, y, th, L in _random_pairs(rng, "ellipse", 2.0, 40, 0.08):
        c = frame_overlaps(x, y, th, L, "ellipse", 2.0)
        if len(c["i"]) != 1 or c["kind"][0] != PAIR_CONTACT:
            continue
        lens = _ellipse(x[0], y[0], th[0], L[0], W).intersection(_ellipse(x[1], y[1], th[1], L[1], W)).area
        ours = c["depth"][0] * c["measure"][0] / 1.5
        assert ours == pytest.approx(lens, rel=2e-3, abs=1e-9), (x, y, th, L)
        checked += 1
    assert checked >= 35


@pytest.mark.parametrize("a_d", [0.25, 1.0, 4.0])
def test_rod_overlap_is_twice_rc_minus_frame_distance(a_d):
    """Rods: the depth is 2 R_c minus the shapely distance of the inner frames."""
    rng = np.random.default_rng(5)
    W, rc = shape_of("rod").sizes(a_d)
    checked = 0
    for x, y, th, L in _random_pairs(rng, "rod", a_d, 25, min(0.05, rc / W)):
        c = frame_overlaps(x, y, th, L, "rod", a_d)
        d = _rod_frame(x[0], y[0], th[0], L[0], W, rc).distance(_rod_frame(x[1], y[1], th[1], L[1], W, rc))
        if d <= 0:
            continue  # frames touch: no distance to compare with
        assert len(c["i"]) == 1
        assert c["depth"][0] == pytest.approx(2 * rc - d, rel=1e-6, abs=1e-9)
        checked += 1
    assert checked >= 20


@pytest.mark.parametrize("shape", ["rod", "ellipse"])
def test_depth_does_not_depend_on_the_periodic_image(shape):
    """A pair across the periodic side has the depth of the same pair side by side."""
    rng = np.random.default_rng(11)
    (x, y, th, L), = _random_pairs(rng, shape, 2.0, 1, 0.03)
    period = 20.0
    inside = frame_overlaps(x, y, th, L, shape, 2.0, period_x=period)
    shifted = x - x.mean() + period / 2  # straddles x = +-period/2
    across = frame_overlaps(shifted, y, th, L, shape, 2.0, period_x=period)
    assert len(inside["i"]) == len(across["i"]) == 1
    assert across["depth"][0] == pytest.approx(inside["depth"][0], rel=1e-9)


def test_ellipse_lens_of_a_deep_overlap():
    """A short ellipse pushed past the middle of a long one: its centre is beyond the
    chord, so its part of the lens is the large segment."""
    a_d = 4.0
    W, _ = shape_of("ellipse").sizes(a_d)
    L = np.array([2 * a_d * W / 2, W])  # a circle of diameter W
    x, y, th = np.array([0.0, 0.0]), np.array([0.0, 0.3 * W]), np.array([0.0, np.pi / 2])
    c = frame_overlaps(x, y, th, L, "ellipse", a_d)
    assert len(c["i"]) == 1 and c["kind"][0] == PAIR_CONTACT
    lens = _ellipse(x[0], y[0], th[0], L[0], W).intersection(_ellipse(x[1], y[1], th[1], L[1], W)).area
    assert c["depth"][0] * c["measure"][0] / 1.5 == pytest.approx(lens, rel=2e-3)


def _daughter_and_mother(shape, a_d, n=8192):
    """Polygons of a mother at division (g = 1) and of one daughter as MODEL.md's division
    places it (half the length, at +L/4 along the axis), axis along x."""
    sh = shape_of(shape)
    W, rc = sh.sizes(a_d)
    L = a_d * W  # L(g = 1) = (1 + g) a_d W / 2
    if shape == "ellipse":
        return _ellipse(0.25 * L, 0.0, 0.0, 0.5 * L, W, n), _ellipse(0.0, 0.0, 0.0, L, W, n), W
    outline = sh.outline
    return (Polygon(outline(0.25 * L, 0.0, 0.0, 0.5 * L, W, rc, n_arc=n // 4)),
            Polygon(outline(0.0, 0.0, 0.0, L, W, rc, n_arc=n // 4)), W)


@pytest.mark.parametrize("a_d", [0.25, 0.5, 1.0, 2.0, 4.0, 8.0])
def test_ellipse_birth_protrusion_matches_polygons(a_d):
    """How far a daughter stands out of her mother: the largest distance of the part of
    the daughter's polygon outside the mother's polygon to the mother's outline."""
    daughter, mother, W = _daughter_and_mother("ellipse", a_d)
    outside = daughter.difference(mother)
    reference = max(mother.exterior.distance(Point(xy)) for xy in shapely.get_coordinates(outside))
    assert shape_of("ellipse").birth_protrusion(a_d) == pytest.approx(reference / W, abs=2e-4)


def test_ellipse_birth_protrusion_analytic_limits():
    """a_d = 1: a circle of radius W/2 and a daughter with semi-axes W/4, W/2 at W/4; the
    daughter's farthest point is W/sqrt(3) from the centre, so 1/sqrt(3) - 1/2. Long
    ellipses: the mother's outline turns flat, and the distance tends to the largest gap
    across the axis, (2 sqrt(u(1-u)) - sqrt(1-u^2)) / 2 over u = x / (L/2)."""
    import scipy.optimize
    protrusion = shape_of("ellipse").birth_protrusion
    assert protrusion(1.0) == pytest.approx(1 / np.sqrt(3) - 0.5, abs=1e-6)
    gap = scipy.optimize.minimize_scalar(lambda u: -(2 * np.sqrt(u * (1 - u)) - np.sqrt(1 - u * u)) / 2,
                                         bounds=(0.5, 0.99), method="bounded", options={"xatol": 1e-10})
    assert protrusion(400.0) == pytest.approx(-gap.fun, abs=1e-4)
    assert protrusion(8.0) < protrusion(400.0)  # the tilted outline: below the gap across


@pytest.mark.parametrize("a_d", [0.25, 0.5, 1.0, 2.0, 4.0, 8.0])
def test_rod_daughters_lie_inside_their_mother(a_d):
    daughter, mother, W = _daughter_and_mother("rod", a_d)
    assert daughter.difference(mother).area < 1e-6 * daughter.area
    assert shape_of("rod").birth_protrusion(a_d) == 0.0
