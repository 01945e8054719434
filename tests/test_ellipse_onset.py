"""The ellipses' onset ramp (``ellipse_onset_chord``): below a chord ``c_0`` the chord
law's force is scaled by ``|c| / c_0``, so it grows like the overlap depth from first
touch instead of like its square root.  Checked against the 60-digit intersection
points of the oracle, against the depth law it is meant to give, for Newton's third law,
and through the engine; ``c_0 = 0`` is the chord law exactly."""

import numpy as np
import pytest

from engine_helpers import forces, model_for, state
from oracles.adversarial import generate_cases
from oracles.reference import as_float, reference_points, size_of
from proliferate.config import ConfigError, validate
from proliferate.contacts import ellipse_contact_force
from proliferate.engine.implicit import ImplicitStepper
from proliferate.engine import Engine
from proliferate.shapes import ellipse


def _pair(e1, e2, k, c0):
    """(fx, fy, tau1, tau2, cx, cy, chord, kind) of ``shapes.ellipse.pair``."""
    x1, y1, t1, l1, w1 = (float(v) for v in e1)
    x2, y2, t2, l2, w2 = (float(v) for v in e2)
    return ellipse.pair(x1, y1, np.cos(t1), np.sin(t1), l1 / 2, w1 / 2, x2, y2, np.cos(t2), np.sin(t2), l2 / 2, w2 / 2,
                        0.0, k, c0, np.empty(6), np.empty(6, dtype=np.bool_))


def _two_point_cases():
    out = []
    for cat in ("generic", "tangent_overlap", "circles"):
        for e1, e2 in generate_cases(cat, 12, seed=7):
            ref = reference_points(e1, e2)
            if len(ref) == 2:
                out.append((e1, e2, as_float(ref)))
    return out


def test_the_ramp_scales_the_chord_law_by_the_exact_chord_over_c0():
    """|F| = k |c| min(1, |c| / c_0) with |c| from the 60-digit intersection points, the
    force along the same line and the torques scaled alike; c_0 spans the sample's
    chords so both sides of it are tested."""
    k = 2.5
    cases = _two_point_cases()
    chords = np.array([np.linalg.norm(ref[1] - ref[0]) for _e1, _e2, ref in cases])
    assert len(cases) >= 20
    for c0_quantile in (0.3, 0.7):
        c0 = float(np.quantile(chords, c0_quantile))
        below = 0
        for (e1, e2, ref), c in zip(cases, chords):
            plain = _pair(e1, e2, k, 0.0)
            ramped = _pair(e1, e2, k, c0)
            expected = k * c * min(1.0, c / c0)
            size = size_of(e1, e2)
            tol = 1e-9 * k * size  # the kernel's chord against the exact one, tangent pairs included
            assert abs(np.hypot(ramped[0], ramped[1]) - expected) <= tol, (e1, e2, c, c0)
            factor = min(1.0, ramped[6] / c0)
            for a, b in zip(ramped[:4], plain[:4]):  # force and both torques, one factor
                assert a == b * factor
            assert ramped[4:] == plain[4:]  # contact point, chord, kind unchanged
            below += c < c0
        assert 0 < below < len(cases)


def test_c0_zero_is_the_chord_law_bit_for_bit():
    """c_0 = 0 gives exactly the contact API's chord law (tested against the oracle in
    test_contacts_ellipse.py), for two-point, four-point and contained pairs alike."""
    cases = [(e1, e2) for e1, e2, _r in _two_point_cases()]
    cases += generate_cases("crossing4", 5, seed=3) + generate_cases("contained", 5, seed=3)
    for e1, e2 in cases:
        f, t1, t2, c, chord, _kind = ellipse_contact_force(e1, e2, 1.7)
        got = _pair(e1, e2, 1.7, 0.0)
        assert got[:7] == (f[0], f[1], t1, t2, c[0], c[1], chord)
        assert _pair(e1, e2, 1.7, 1e-300) == got  # no chord is this short: untouched


def test_the_ramped_force_grows_like_the_depth_from_first_touch():
    """Two equal ellipses flank to flank, overlapping by h: the chord is sqrt(8 rho h)
    with rho = a^2 / (2 b) (each flank's radius of curvature a^2 / b, two in series), so
    the chord law gives F ~ sqrt(h) and the ramp F = 8 rho k h / c_0, a finite stiffness
    where the chord law's is infinite."""
    a, b, k = 1.5, 0.5, 3.0
    rho_eff = 0.5 * a * a / b  # two equal flanks
    c0 = 0.4
    f_of = {}
    for h in (1e-6, 4e-6, 1.6e-5):
        e1 = (0.0, 0.0, 0.0, 2 * a, 2 * b)
        e2 = (0.0, 2 * b - h, 0.0, 2 * a, 2 * b)
        plain, ramped = _pair(e1, e2, k, 0.0), _pair(e1, e2, k, c0)
        f_of[h] = (abs(plain[1]), abs(ramped[1]))
        assert abs(ramped[1]) == pytest.approx(8 * rho_eff * k * h / c0, rel=2e-3)
    hs = sorted(f_of)
    for h1, h2 in zip(hs, hs[1:]):  # depth x4
        assert f_of[h2][0] / f_of[h1][0] == pytest.approx(2.0, rel=1e-3)  # sqrt
        assert f_of[h2][1] / f_of[h1][1] == pytest.approx(4.0, rel=1e-3)  # linear


def test_newtons_third_law_and_swap_with_the_ramp():
    cases = _two_point_cases()
    c0 = float(np.median([np.linalg.norm(r[1] - r[0]) for _a, _b, r in cases]))
    for e1, e2, _ref in cases:
        f12 = _pair(e1, e2, 1.0, c0)
        f21 = _pair(e2, e1, 1.0, c0)
        scale = size_of(e1, e2)
        assert f12[0] == pytest.approx(-f21[0], abs=1e-12 * scale)
        assert f12[1] == pytest.approx(-f21[1], abs=1e-12 * scale)
        assert f12[2] == pytest.approx(f21[3], abs=1e-12 * scale * scale)
        assert f12[3] == pytest.approx(f21[2], abs=1e-12 * scale * scale)


def test_the_engine_applies_the_ramp_of_the_config():
    """model.smoothing is c_0 = ellipse_onset_chord x W; a two-body force of the engine is
    the ramped pair's."""
    cfg = dict(shape="ellipse", aspect=2.0, geometry="colony", ellipse_onset_chord=0.3)
    _cfg, m, grid = model_for(cfg)
    assert m.smoothing == pytest.approx(0.3 * m.width)
    assert model_for(dict(cfg, ellipse_onset_chord=0.0))[1].smoothing == 0.0
    assert model_for(dict(shape="rod", aspect=2.0, geometry="colony", ellipse_onset_chord=0.3))[1].smoothing == 0.0
    W = m.width
    L = 1.5 * W  # g = 0.5
    st = state([0.0, 0.0], [0.0, 0.995 * W], [0.0, 0.1], [0.5, 0.5])
    f = forces(st, m, grid)
    ref = _pair((0.0, 0.0, 0.0, L, W), (0.0, 0.995 * W, 0.1, L, W), m.stiffness, m.smoothing)
    plain = _pair((0.0, 0.0, 0.0, L, W), (0.0, 0.995 * W, 0.1, L, W), m.stiffness, 0.0)
    assert ref[6] < m.smoothing and abs(ref[1]) < 0.9 * abs(plain[1])  # in the ramp
    assert f["fx"][0] == pytest.approx(ref[0], rel=1e-12) and f["fy"][0] == pytest.approx(ref[1], rel=1e-12)


def test_the_ramp_is_refused_with_walls_and_sends_implicit_to_its_residual_solver():
    with pytest.raises(ConfigError, match="'ellipse_onset_chord'/'channel_walls'.*pair contacts only"):
        validate(dict(shape="ellipse", ellipse_onset_chord=0.1, channel_walls=True))
    validate(dict(shape="rod", ellipse_onset_chord=0.1, channel_walls=True))  # a rod run ignores it
    with pytest.raises(ConfigError, match="'ellipse_onset_chord': 1.5 is out of range"):
        validate(dict(ellipse_onset_chord=1.5))
    base = dict(shape="ellipse", aspect=2.0, geometry="colony", integrator="implicit")
    assert ImplicitStepper(Engine(validate(base))).conservative
    assert not ImplicitStepper(Engine(validate(dict(base, ellipse_onset_chord=0.1)))).conservative
