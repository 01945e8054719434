"""Property-based tests (hypothesis) of the contact kernels and the order parameters:
symmetries that hold for every input, not just for the drawn examples of the other tests.

Rods ``(x, y, theta, L, W, R_c)`` and ellipses ``(x, y, theta, L, W)`` (the contact
API's one order) are drawn
with the model's shapes (a_d in [0.25, 8], g in [0, 1]) at distances where they touch
about half the time.
"""

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, example, given, settings
from hypothesis import strategies as st

from proliferate.analysis import nematic_tensor, scalar_order
from proliferate.contacts import ellipse_contact_force, rod_contact_force, rounded_rect_contact

SETTINGS = settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
angle = st.floats(0.0, 2 * np.pi)
a_d = st.floats(0.25, 8.0)
g = st.floats(0.0, 1.0)
unit = st.floats(-1.0, 1.0)


def _sizes(ad, gg):
    W = np.sqrt(2 / ad)
    return (1 + gg) * ad * W / 2, W, min(1.0, ad / 2) * W / 2


def _offset(draw, L1, L2, W):
    """Centre of the second particle: within reach, but not on top of the first (the
    direction between coincident centres is a convention, not a symmetry)."""
    reach = 0.5 * (max(L1, W) + max(L2, W))
    r = draw(st.floats(0.05 * W, reach))
    phi = draw(angle)
    return r * np.cos(phi), r * np.sin(phi)


@st.composite
def _pair(draw):
    """Two particles of one run (same a_d, any g): sizes, the second's centre, angles."""
    ad = draw(a_d)
    L1, W, R = _sizes(ad, draw(g))
    L2, _, _ = _sizes(ad, draw(g))
    return L1, L2, W, R, _offset(draw, L1, L2, W), draw(angle), draw(angle)


def rod_pairs():
    return _pair().map(lambda p: ((0.0, 0.0, p[5], p[0], p[2], p[3]),
                                  (p[4][0], p[4][1], p[6], p[1], p[2], p[3])))


def ellipse_pairs():
    return _pair().map(lambda p: ((0.0, 0.0, p[5], p[0], p[2]),
                                  (p[4][0], p[4][1], p[6], p[1], p[2])))


def _cross(a, b):
    return a[0] * b[1] - a[1] * b[0]


def _rotated(p, phi, kind):
    R = np.array([[np.cos(phi), -np.sin(phi)], [np.sin(phi), np.cos(phi)]])
    c = R @ np.array(p[:2])
    return (c[0], c[1], p[2] + phi) + tuple(p[3:])  # one order for both shapes


def _frames_meet(kind, p, q):
    """Rod pairs outside what the engine accepts or at a measure-zero convention: an
    overlap beyond max_overlap = 0.5 W (the engine stops the run; nested frames have no
    swap-symmetric normal), or frames that exactly touch or share points (signed frame
    distance 0 to rounding: the normal is then a convention of the separating-axis
    test, and hypothesis, fond of round numbers, finds such pairs at once)."""
    if kind != "rod":
        return False
    sd = rounded_rect_contact(p, q)[0]
    return abs(sd) <= 1e-9 * max(p[3], p[4]) or p[5] + q[5] - sd > 0.5 * p[4]


def _forces(kind, p, q):
    if kind == "rod":
        f, t1, t2, _c, _h = rod_contact_force(p, q, 100.0)
    else:
        f, t1, t2, _c, _h, _kind = ellipse_contact_force(p, q, 100.0)
    return f, t1, t2


def _scale(kind, p, q):
    size = max(p[3], p[4]) if kind == "rod" else 0.5 * max(p[3], p[4])  # ellipses: the larger semi-axis
    return 100.0 * size * (1 + size)


@pytest.mark.parametrize("kind,pairs", [("rod", rod_pairs()), ("ellipse", ellipse_pairs())])
def test_newton_swap_and_angular_momentum(kind, pairs):
    @SETTINGS
    @given(pairs)
    def check(pair):
        p, q = pair
        assume(not _frames_meet(kind, p, q))
        f, t1, t2 = _forces(kind, p, q)
        fs, s2, s1 = _forces(kind, q, p)
        tol = 1e-9 * _scale(kind, p, q)
        assert np.allclose(f, -fs, atol=tol)  # swap the pair: the same contact
        assert abs(t1 - s1) <= tol and abs(t2 - s2) <= tol
        # no net torque about the origin: tau1 + tau2 + r1 x F + r2 x (-F) = 0
        assert abs(t1 + t2 + _cross(p[:2], f) - _cross(q[:2], f)) <= tol

    check()


@pytest.mark.parametrize("kind,pairs", [("rod", rod_pairs()), ("ellipse", ellipse_pairs())])
def test_translation_and_rotation_invariance(kind, pairs):
    @SETTINGS
    @given(pairs, st.floats(-50, 50), st.floats(-50, 50), angle)
    def check(pair, dx, dy, phi):
        p, q = pair
        assume(not _frames_meet(kind, p, q))
        f, t1, t2 = _forces(kind, p, q)
        tol = 1e-8 * _scale(kind, p, q)
        shift = lambda r: (r[0] + dx, r[1] + dy) + tuple(r[2:])
        fs, u1, u2 = _forces(kind, shift(p), shift(q))
        assert np.allclose(fs, f, atol=tol) and abs(u1 - t1) <= tol and abs(u2 - t2) <= tol
        R = np.array([[np.cos(phi), -np.sin(phi)], [np.sin(phi), np.cos(phi)]])
        fr, r1, r2 = _forces(kind, _rotated(p, phi, kind), _rotated(q, phi, kind))
        assert np.allclose(fr, R @ f, atol=tol) and abs(r1 - t1) <= tol and abs(r2 - t2) <= tol

    check()


_OBLATE = (0.7071067811865476, 1.4142135623730951, 0.3535533905932738)


@SETTINGS
@given(rod_pairs(), st.floats(0.3, 3.0))
@example(((0.0, 0.0, 0.0, *_OBLATE), (0.25, 0.0, 2e-9, *_OBLATE)), 1.5)  # the found pair, just outside the band
def test_rod_force_scales_as_hertz(pair, lam):
    """Lengths times lam: F = (Y/2) sqrt(R_eff) h^1.5 grows as lam^2, torques as lam^3.

    Not within 1e-9 rad of sides parallel (other than exactly): there the closest-point
    rule takes the midpoint of the stretch whose gap is within TIE_TOLERANCE (1e-13 of
    the size) of its least, and that stretch is set by the gap's last three digits, so
    its torque moves with rounding (found by hypothesis in session 15: a tilt of 1e-13
    gave a torque 0.34 between the 0 of parallel and the 2.30 of a tilt of 1e-9, and
    0.5% off its scaled value). The kink itself is
    test_the_closest_point_potential_has_a_kink_at_parallel_sides."""
    p, q = pair
    assume(not _frames_meet("rod", p, q))
    tilt = abs(np.sin(2.0 * (q[2] - p[2])))  # zero where some pair of sides is parallel
    assume(tilt == 0.0 or tilt > 1e-9)
    f, t1, t2 = _forces("rod", p, q)
    scale = lambda r: (r[0] * lam, r[1] * lam, r[2], r[3] * lam, r[4] * lam, r[5] * lam)
    fl, l1, l2 = _forces("rod", scale(p), scale(q))
    tol = 1e-8 * _scale("rod", p, q) * lam**3
    assert np.allclose(fl, lam**2 * f, atol=tol)
    assert abs(l1 - lam**3 * t1) <= tol and abs(l2 - lam**3 * t2) <= tol


@SETTINGS
@given(ellipse_pairs(), st.floats(0.3, 3.0))
def test_ellipse_force_scales_with_the_chord(pair, lam):
    """Lengths times lam: the chord, so the force k_e |c|, grows as lam, torques as lam^2."""
    p, q = pair
    f, t1, t2 = _forces("ellipse", p, q)
    scale = lambda r: (r[0] * lam, r[1] * lam, r[2], r[3] * lam, r[4] * lam)
    fl, l1, l2 = _forces("ellipse", scale(p), scale(q))
    tol = 1e-7 * _scale("ellipse", p, q) * lam**2
    assert np.allclose(fl, lam * f, atol=tol)
    assert abs(l1 - lam**2 * t1) <= tol and abs(l2 - lam**2 * t2) <= tol


@SETTINGS
@given(st.sampled_from(["rod", "ellipse"]), a_d, st.floats(0.0, 1.0), st.floats(0.01, 0.9))
def test_force_is_continuous_in_the_overlap(kind, ad, gg, depth):
    """Two parallel particles pressed together across their width: the force grows
    smoothly from zero at first touch.  Rods up to 0.9 of 2 R_c: beyond it the inner
    frames meet, and for frames that are segments (oblate rods near birth) the
    closest-point law then jumps to the sideways direction (docs/model.md); the
    engine counts those contacts as frame penetrations."""
    L, W, R = _sizes(ad, gg)
    h = depth * 2 * R if kind == "rod" else 0.2 * depth * W

    def push(h):
        if kind == "rod":
            return _forces(kind, (0.0, 0.0, 0.0, L, W, R), (0.0, W - h, 0.0, L, W, R))[0]
        return _forces(kind, (0.0, 0.0, 0.0, L, W), (0.0, W - h, 0.0, L, W))[0]

    # at first touch: nothing, up to the ellipses' tangency chord from rounding, about
    # 2 sqrt(rho delta) for curvature radius rho = (L/2)^2 / (W/2) where they touch and a
    # separation error delta ~ eps W: 1e-7 sqrt(rho W) (with W alone in place of
    # sqrt(rho W), long ellipses near division exceeded it: a_d 7.8, g 0.875, by 1.09x)
    rho = (L / 2) ** 2 / (W / 2)
    assert np.hypot(*push(0.0)) <= 100.0 * 1e-7 * np.sqrt(rho * W)
    f1, f2 = push(h), push(h * (1 + 1e-6))
    assert abs(f1[0]) <= 1e-9 * abs(f1[1])  # along the line of centres
    assert f1[1] < 0 and f2[1] < f1[1]  # particle 1 is pushed down, harder when deeper
    assert abs(f2[1] - f1[1]) <= 1e-5 * abs(f1[1])  # no jump


@SETTINGS
@given(st.lists(angle, min_size=2, max_size=60), st.randoms(use_true_random=False), angle)
def test_order_is_invariant_under_relabelling_and_rotation(thetas, rnd, phi):
    th = np.array(thetas)
    perm = th.copy()
    rnd.shuffle(perm)
    assert np.allclose(nematic_tensor(perm), nematic_tensor(th), atol=1e-12)
    assert scalar_order(perm) == pytest.approx(scalar_order(th), abs=1e-12)
    # nematic: theta and theta + pi are the same; a global rotation keeps xi
    assert scalar_order(th + np.pi) == pytest.approx(scalar_order(th), abs=1e-9)
    assert scalar_order(th + phi) == pytest.approx(scalar_order(th), abs=1e-9)
    assert 0.0 <= scalar_order(th) <= 1.0 + 1e-12
