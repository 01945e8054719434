"""Contact potentials (``contacts.potentials``): the energies whose gradients must be the
engine's forces, checked against independent references (shapely polygons for the
overlap area, central differences of the energy against the force kernels), their
invariances, and the one place the rods' closest-point law is not smooth."""

import numpy as np
import pytest
import shapely.affinity as sa
import shapely.geometry as sg

from proliferate.contacts import ellipse_contact_force, ellipse_crossings, rod_contact_force
from proliferate.contacts.potentials import (
    ellipse_contact_energy, ellipse_wall_energy, rod_contact_energy, rod_wall_energy, segment_shape,
)
from proliferate.shapes import ellipse as ellipse_shape
from proliferate.shapes import rod as rod_shape


def _ellipse_polygon(e, k=4096):
    x, y, t, L, W = e
    p = sa.scale(sg.Point(0, 0).buffer(1.0, k // 4), L / 2, W / 2, origin=(0, 0))
    return sa.translate(sa.rotate(p, t, use_radians=True, origin=(0, 0)), x, y)


def _random_crossing_pairs(count, seed):
    """Crossing ellipse pairs of mixed sizes and overlaps, with their point counts."""
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < count:
        e1 = (0.0, 0.0, rng.uniform(0, np.pi), rng.uniform(1.0, 4.0), rng.uniform(0.6, 1.2))
        r = rng.uniform(0.3, 2.2)
        a = rng.uniform(0, 2 * np.pi)
        e2 = (r * np.cos(a), r * np.sin(a), rng.uniform(0, np.pi), rng.uniform(1.0, 4.0), rng.uniform(0.6, 1.2))
        k = len(ellipse_crossings(e1, e2))
        if k in (2, 4):
            out.append((e1, e2, k))
    return out


def test_ellipse_overlap_area_matches_shapely_for_two_and_four_point_crossings():
    pairs = _random_crossing_pairs(40, seed=1)
    assert {k for _, _, k in pairs} == {2, 4}
    for e1, e2, _k in pairs:
        ref = _ellipse_polygon(e1).intersection(_ellipse_polygon(e2)).area
        # a 4096-gon loses a relative (2 pi / 4096)^2 / 6 = 4e-7 of each ellipse's area
        assert ellipse_contact_energy(e1, e2, 1.0) == pytest.approx(ref, rel=2e-5, abs=1e-7)


def test_a_shallow_lens_keeps_its_area_to_the_float64_floor():
    """Two circles of radius 1 at distance 2 - h: lens area 2 acos(1 - h/2)... exact."""
    for h in (1e-2, 1e-4, 1e-6):
        d = 2.0 - h
        exact = 2.0 * np.arccos(d / 2) - 0.5 * d * np.sqrt(4 - d * d)
        got = ellipse_contact_energy((0, 0, 0.3, 2, 2), (d, 0, 1.1, 2, 2), 1.0)
        assert got == pytest.approx(exact, rel=1e-6)


def test_segment_shape_series_meets_the_closed_form():
    for t in (1e-2 * (1 - 1e-12), 1e-2, 3e-3):
        assert segment_shape(t) == pytest.approx(t - np.sin(t), rel=1e-9)


def _gradient(energy, p, k, h):
    a, b = list(p), list(p)
    a[k] += h
    b[k] -= h
    return (energy(a) - energy(b)) / (2 * h)


def test_the_chord_law_is_the_gradient_of_the_overlap_area():
    """Force (both components) and both torques equal -k_e grad(A), central differences."""
    k_e = 3.0
    for e1, e2, _k in _random_crossing_pairs(20, seed=2):
        f, t1, t2, _c, _m, kind = ellipse_contact_force(e1, e2, k_e)
        assert kind == "crossing"
        h = 1e-6
        g1 = [_gradient(lambda p: ellipse_contact_energy(p, e2, k_e), e1, k, h) for k in range(3)]
        g2 = _gradient(lambda p: ellipse_contact_energy(e1, p, k_e), e2, 2, h)
        scale = np.hypot(*f) + 1e-3
        assert np.allclose([f[0], f[1], t1, t2], [-g1[0], -g1[1], -g1[2], -g2], atol=1e-6 * scale)


def _tilted_rod_pairs(count, seed):
    """Touching rod pairs, never near-parallel (the closest points are unique)."""
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < count:
        a_d = rng.choice([0.5, 1.0, 2.0, 4.0])
        W = 1.0
        rc = rod_shape.corner_radius(a_d, W)
        L1, L2 = a_d * W * rng.uniform(1.0, 2.0, 2)
        r1 = (0.0, 0.0, 0.0, L1, W, rc)
        t2 = rng.uniform(0.2, np.pi - 0.2)
        r = rng.uniform(0.2, 0.5 * (L1 + L2))
        a = rng.uniform(0, 2 * np.pi)
        r2 = (r * np.cos(a), r * np.sin(a), t2, L2, W, rc)
        h = rod_contact_force(r1, r2, 1.0)[4]
        if 0.0 < h < 0.2 * W:
            out.append((r1, r2))
    return out


def test_the_closest_point_hertz_law_is_the_gradient_of_its_potential():
    Y = 5.0
    for r1, r2 in _tilted_rod_pairs(20, seed=3):
        f, t1, t2, _c, h = rod_contact_force(r1, r2, Y, rule="closest")
        d = 1e-7
        g1 = [_gradient(lambda p: rod_contact_energy(p, r2, Y), r1, k, d) for k in range(3)]
        g2 = _gradient(lambda p: rod_contact_energy(r1, p, Y), r2, 2, d)
        scale = np.hypot(*f)
        assert scale > 0
        assert np.allclose([f[0], f[1], t1, t2], [-g1[0], -g1[1], -g1[2], -g2], atol=1e-5 * scale), (r1, r2)


def test_potentials_are_symmetric_and_invariant_under_rigid_motions():
    rng = np.random.default_rng(4)

    def moved(p, c, s, tx, ty, phi):
        x, y = p[0], p[1]
        return (c * x - s * y + tx, s * x + c * y + ty, p[2] + phi, *p[3:])

    for (e1, e2, _k), (r1, r2) in zip(_random_crossing_pairs(6, 5), _tilted_rod_pairs(6, 6)):
        phi = rng.uniform(0, 2 * np.pi)
        tx, ty = rng.uniform(-50, 50, 2)
        c, s = np.cos(phi), np.sin(phi)
        for energy, p1, p2 in ((ellipse_contact_energy, e1, e2), (rod_contact_energy, r1, r2)):
            u = energy(p1, p2, 1.0)
            assert u > 0
            assert energy(p2, p1, 1.0) == pytest.approx(u, rel=1e-9)
            assert energy(moved(p1, c, s, tx, ty, phi), moved(p2, c, s, tx, ty, phi), 1.0) == pytest.approx(u, rel=1e-6)


@pytest.mark.parametrize("side", [1.0, -1.0])
def test_wall_forces_are_the_gradients_of_the_wall_potentials(side):
    wall_x, Y = 5.0, 7.0
    rng = np.random.default_rng(int(side + 2))
    for _ in range(10):
        th = rng.uniform(0.1, np.pi - 0.1)
        # rods: corner radius 0.5, frame half-extents (1.0, 0)
        hx, hy, rc = 1.0, 0.0, 0.5
        xi = side * (wall_x - rc - hx * abs(np.cos(th)) + rng.uniform(0.01, 0.1))
        for kernel, energy, args in (
            (rod_shape.wall_side, rod_wall_energy, (hx, hy, rc)),
        ):
            def U(p):
                return energy(side, p[0], p[1], np.cos(p[2]), np.sin(p[2]), *args, Y, wall_x)

            touching, f, lx, ly, _h = kernel(side, xi, 0.3, np.cos(th), np.sin(th), *args, Y, wall_x)
            assert touching
            fx = -side * f
            p = [xi, 0.3, th]
            assert _gradient(U, p, 0, 1e-7) == pytest.approx(-fx, rel=1e-5)
            assert _gradient(U, p, 2, 1e-7) == pytest.approx(ly * fx, rel=1e-5, abs=1e-9 * f)
        a, b = 1.5, 0.5
        hs = np.hypot(a * np.cos(th), b * np.sin(th))
        xe = side * (wall_x - hs + rng.uniform(0.01, 0.2))

        def Ue(p):
            return ellipse_wall_energy(side, p[0], p[1], np.cos(p[2]), np.sin(p[2]), a, b, Y, wall_x)

        touching, f, lx, ly, _h = ellipse_shape.wall_side(side, xe, 0.3, np.cos(th), np.sin(th), a, b, 0.0, Y, wall_x)
        assert touching
        fx = -side * f
        p = [xe, 0.3, th]
        assert _gradient(Ue, p, 0, 1e-7) == pytest.approx(-fx, rel=1e-5)
        assert _gradient(Ue, p, 2, 1e-7) == pytest.approx(ly * fx, rel=1e-5, abs=1e-9 * f)


def test_the_closest_point_potential_has_a_kink_at_parallel_sides():
    """Two pressed side-by-side rods: the closest-point torque does not vanish as the
    relative angle goes to zero, it changes sign (U grows like |phi|: a rotated rod's
    end moves into its neighbour).  So parallel alignment is a non-smooth minimum of
    U; the load-centroid rule's torque is continuous there.  This is why explicit steps
    chatter with this rule and why a backward-Euler residual cannot be driven to zero
    there (docs/speed_accuracy.md, section 6)."""
    W, rc = 1.0, 0.5
    r1 = (0.0, 0.0, 0.0, 4.0, W, rc)
    torques = {}
    for rule in ("closest", "load_centroid"):
        torques[rule] = [rod_contact_force(r1, (0.2, 0.97 * W, phi, 4.0, W, rc), 1.0, rule=rule)[2]
                         for phi in (1e-6, -1e-6)]
    t_plus, t_minus = torques["closest"]
    f = rod_contact_force(r1, (0.2, 0.97 * W, 0.0, 4.0, W, rc), 1.0)[0]
    lever = np.hypot(*f) * 1.0  # force times a lever of order the half frame length
    assert t_plus * t_minus < 0 and abs(t_plus - t_minus) > 0.5 * lever
    lc_plus, lc_minus = torques["load_centroid"]
    assert abs(lc_plus - lc_minus) < 1e-3 * lever
