"""Ellipse intersections and the chord law against a 60-digit reference."""

import functools

import numpy as np
import pytest

from proliferate.contacts import ellipse_contact_force, ellipse_crossings
from oracles.adversarial import CATEGORIES, generate_cases, naive_intersections
from oracles.reference import as_float, evaluate_case, reference_points, size_of

N_CASES = 40


@functools.lru_cache(maxsize=None)
def _cases_with_reference(category):
    cases = generate_cases(category, N_CASES, seed=1) + generate_cases(category, N_CASES // 2, seed=11)
    return [(e1, e2, as_float(reference_points(e1, e2))) for e1, e2 in cases]


@pytest.mark.parametrize("category", CATEGORIES)
def test_counts_and_points_match_reference(category):
    rng = np.random.default_rng(7)
    failures = []
    for e1, e2, ref in _cases_with_reference(category):
        r = evaluate_case(e1, e2, ellipse_crossings, rng, reference=ref)
        assert r["even"], (e1, e2, r)
        if not (r["count_ok"] and r["points_ok"]):
            failures.append((e1, e2, r))
    assert not failures, failures[:3]


def test_expected_counts_by_construction():
    """Counts known without any solver: gaps 0, containment 0, crossings 4, overlaps 2."""
    for cat, n in (("tangent_gap", 0), ("contained", 0), ("crossing4", 4), ("tangent_overlap", 2),
                   ("daughters_grown", 2), ("circles", 2), ("circles_same_x", 2)):
        for e1, e2 in generate_cases(cat, N_CASES, seed=3):
            assert len(ellipse_crossings(e1, e2)) == n, (cat, e1, e2)


def test_checker_catches_the_naive_quartic():
    """The same judge must fail the textbook solver somewhere, or it proves nothing."""
    rng = np.random.default_rng(0)
    bad = 0
    for cat in ("tangent_overlap", "far_from_origin", "daughters_grown", "circles_same_x"):
        for e1, e2, ref in _cases_with_reference(cat)[:10]:
            r = evaluate_case(e1, e2, naive_intersections, rng, reference=ref)
            bad += not (r["count_ok"] and r["points_ok"] and r["even"])
    assert bad > 0


@pytest.mark.parametrize("category", ["tangent_overlap", "daughters_grown", "generic", "far_from_origin", "circles"])
def test_chord_midpoint_and_direction(category):
    """Two-point contacts: force normal to the true chord, at its midpoint, of size k|c|."""
    k = 3.0
    rng = np.random.default_rng(2)
    for e1, e2, ref in _cases_with_reference(category):
        if len(ref) != 2:
            continue
        # the length of a nearly tangent chord is as ill-conditioned as its ends
        ends_tol = evaluate_case(e1, e2, ellipse_crossings, rng, reference=ref)["tol"]
        size = size_of(e1, e2)
        chord = ref[1] - ref[0]
        mid = 0.5 * (ref[0] + ref[1])
        f, _t1, _t2, c, m, kind = ellipse_contact_force(e1, e2, k)
        assert kind == "crossing"
        pos = max(abs(e1[0]), abs(e1[1]))
        assert np.hypot(*(c - mid)) <= 2e-14 * size + 4 * np.spacing(pos), (e1, e2)
        direction_err = abs(f @ chord) / (np.linalg.norm(f) * np.linalg.norm(chord))
        # the reference chord of a nearly tangent pair is itself only as good as its ends
        ends_err = 4 * np.spacing(max(pos, size)) / np.linalg.norm(chord)
        assert direction_err <= 1e-14 + ends_err, (e1, e2, direction_err)
        # and it points the way that shrinks the overlap (U = k_e * lens area): moving 1
        # along +f loses area, along -f gains it (shapely polygons, no kernel involved)
        h = 1e-4 * size
        step = h * f / np.linalg.norm(f)
        lens = lambda d: _polygon(e1, d).intersection(_polygon(e2)).area
        assert lens(step) < lens(-step), (e1, e2)
        assert abs(np.linalg.norm(f) / k - np.linalg.norm(chord)) <= 1e-13 * size + 2 * ends_tol


def _polygon(e, shift=(0.0, 0.0), segments=2048):
    """An ellipse as a shapely polygon (vertices on the outline), moved by ``shift``."""
    from shapely.geometry import Polygon

    cx, cy, t, length, width = e
    a, b = length / 2, width / 2
    s = np.linspace(0, 2 * np.pi, segments, endpoint=False)
    u, v = a * np.cos(s), b * np.sin(s)
    return Polygon(np.column_stack([cx + shift[0] + np.cos(t) * u - np.sin(t) * v,
                                    cy + shift[1] + np.sin(t) * u + np.cos(t) * v]))


def _force_tol(k, e1, e2, chord, shift=0.0):
    """Rounding bound for a chord force: the ends of a chord of length c move by
    ~ eps * size * size / c when the inputs move by eps * size (tangency conditioning)."""
    size = size_of(e1, e2)
    pos = size + max(abs(np.asarray(e1[:2])).max(), abs(np.asarray(e2[:2])).max(), abs(shift))
    eps = np.finfo(float).eps
    return k * (64 * eps * pos + 8 * eps * pos * size / max(chord, 1e-300))


def _all_pairs():
    out = []
    for cat in ("generic", "crossing4", "tangent_overlap", "contained", "circles"):
        out += generate_cases(cat, 10, seed=5)
    return out


def test_swap_newton_and_torque_balance():
    k = 2.0
    for e1, e2 in _all_pairs():
        f12, ta, tb, _c, m, kind = ellipse_contact_force(e1, e2, k)
        f21, tb2, ta2, _c2, m2, kind2 = ellipse_contact_force(e2, e1, k)
        scale = k * size_of(e1, e2)
        tol = _force_tol(k, e1, e2, m)
        assert kind == kind2
        assert np.allclose(f12, -f21, atol=tol, rtol=0), (e1, e2)
        assert abs(ta - ta2) <= 2 * tol and abs(tb - tb2) <= 2 * tol
        # total angular momentum change: tau1 + tau2 + r1 x F1 + r2 x F2 = 0
        r1, r2 = np.array(e1[:2]), np.array(e2[:2])
        cross = lambda a, b: a[0] * b[1] - a[1] * b[0]
        total = ta + tb + cross(r1, f12) + cross(r2, -f12)
        assert abs(total) <= 1e-13 * scale * (1 + np.abs(r1).max()), (e1, e2, total)
        p = ellipse_crossings(e1, e2)
        q = ellipse_crossings(e2, e1)
        assert len(p) == len(q)
        for a in p:
            assert np.min(np.hypot(*(q - a).T)) < tol / k


def test_translation_and_rotation_invariance():
    k = 1.5
    rng = np.random.default_rng(11)
    for e1, e2 in _all_pairs():
        f, ta, tb, c, m, kind = ellipse_contact_force(e1, e2, k)
        p = ellipse_crossings(e1, e2)
        shift = rng.uniform(-100, 100, 2)
        s1 = (e1[0] + shift[0], e1[1] + shift[1]) + e1[2:]
        s2 = (e2[0] + shift[0], e2[1] + shift[1]) + e2[2:]
        fs, tas, tbs, cs, ms, _ = ellipse_contact_force(s1, s2, k)
        tol = _force_tol(k, e1, e2, m, shift=np.abs(shift).max())
        assert np.allclose(fs, f, atol=tol) and abs(tas - ta) < 2 * tol and abs(tbs - tb) < 2 * tol
        assert np.allclose(ellipse_crossings(s1, s2), p + shift, atol=tol / k)
        phi = rng.uniform(0, 2 * np.pi)
        R = np.array([[np.cos(phi), -np.sin(phi)], [np.sin(phi), np.cos(phi)]])
        r1 = tuple(R @ e1[:2]) + (e1[2] + phi, e1[3], e1[4])
        r2 = tuple(R @ e2[:2]) + (e2[2] + phi, e2[3], e2[4])
        fr, tar, tbr, cr, mr, _ = ellipse_contact_force(r1, r2, k)
        tol = _force_tol(k, e1, e2, m)
        assert np.allclose(fr, R @ f, atol=tol) and abs(tar - ta) < 2 * tol
        pr = ellipse_crossings(r1, r2)
        assert len(pr) == len(p)
        for a in p @ R.T:
            assert np.min(np.hypot(*(pr - a).T)) < tol / k


def test_containment_rule():
    k = 2.0
    outer = (0.0, 0.0, 0.3, 2.0, 1.2)  # semi-axes 1 and 0.6
    inner = (0.1, 0.05, 1.0, 0.6, 0.4)  # semi-axes 0.3 and 0.2
    f, ta, tb, c, m, kind = ellipse_contact_force(inner, outer, k)
    assert kind == "contained"
    d = np.array(inner[:2]) - np.array(outer[:2])
    assert np.allclose(f, k * 2 * 0.2 * d / np.linalg.norm(d))
    assert ta == 0.0 and tb == 0.0
    f2, *_ = ellipse_contact_force(outer, inner, k)
    assert np.allclose(f2, -f)


def test_disjoint_gives_nothing():
    f, ta, tb, c, m, kind = ellipse_contact_force((0, 0, 0, 2, 1), (2.5, 0, 0, 2, 1), 1.0)
    assert kind == "disjoint" and not f.any() and ta == 0 and tb == 0


def test_bad_input_is_rejected():
    with pytest.raises(ValueError, match="semi-axes"):
        ellipse_crossings((0, 0, 0, -2, 2), (0, 0, 0, 2, 2))


def test_a_small_ellipse_poking_out_of_a_large_one_is_found_in_either_order():
    """Chords of 1e-7 .. 1e-5 of the large size whose count of 2 float64 determines (it
    survives a one-ulp change of any input): the kernel finds both points whichever
    ellipse comes first.  Before the fix (always the first ellipse's frame, dips shallower
    than the coefficients' rounding bound taken for tangency) 30 of 55 such cases in the
    1e-7 decade were missed (tests/report_poking_out.py)."""
    from oracles.reference import poking_chord, stable_count

    checked = 0
    for e1, e2 in generate_cases("poking_out", 60, seed=21):
        ref = as_float(reference_points(e1, e2))
        if len(ref) != 2 or poking_chord(ref, e1, e2) < 1e-7 or not stable_count(e1, e2, 2):
            continue
        checked += 1
        for p, q in ((e1, e2), (e2, e1)):
            assert len(ellipse_crossings(p, q)) == 2, (p, q)
            kind = ellipse_contact_force(p, q, 1.0)[5]
            assert kind == "crossing", (p, q)
    assert checked >= 20


def _scalars(e):
    x, y, t, length, width = (float(v) for v in e)
    return x, y, np.cos(t), np.sin(t), length / 2, width / 2


def _random_neighbour_pairs(n, seed):
    """Pairs of ellipses (aspects 1-6) at centre distances around the sum of their
    bounding radii and below: the candidate pairs of a dense pack, touching or not."""
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(n):
        w1, w2 = rng.uniform(0.5, 1.5, 2)
        l1, l2 = w1 * rng.uniform(1, 6), w2 * rng.uniform(1, 6)
        if rng.uniform() < 0.3:  # some oblate ones (axis across)
            l1, w1 = w1, l1
        t1, t2 = rng.uniform(-np.pi, np.pi, 2)
        if rng.uniform() < 0.5:  # nematic neighbours
            t2 = t1 + rng.normal(0, 0.1)
        reach = 0.5 * (max(l1, w1) + max(l2, w2))
        d = reach * rng.uniform(0.2, 1.0)
        phi = rng.uniform(-np.pi, np.pi)
        x1, y1 = rng.uniform(-50, 50, 2)
        out.append(((x1, y1, t1, l1, w1), (x1 + d * np.cos(phi), y1 + d * np.sin(phi), t2, l2, w2)))
    return out


def test_the_separating_axis_shortcut_changes_no_result():
    """The chord law with the shortcut is bit-for-bit the root search on every pair, a
    pair the axes call separated is disjoint by shapely too, and the sample has both
    kinds (else the comparison would prove nothing)."""
    from proliferate.contacts.ellipse import separated
    from proliferate.contacts.forces import ellipse_pair_force, solved_ellipse_pair_force

    pairs = _random_neighbour_pairs(3000, seed=4)
    for cat in CATEGORIES:
        pairs += generate_cases(cat, N_CASES, seed=9)
    roots, entering = np.empty(6), np.empty(6, dtype=np.bool_)
    n_separated = n_solved_disjoint_unseparated = 0
    for e1, e2 in pairs:
        p1, p2 = _scalars(e1), _scalars(e2)
        fast = ellipse_pair_force(*p1, *p2, 7.0, roots, entering)
        full = solved_ellipse_pair_force(*p1, *p2, 7.0, roots, entering)
        assert fast == full, (e1, e2, fast, full)
        sep = separated(*p1, *p2)
        assert sep == separated(*p2, *p1), (e1, e2)
        if sep:
            n_separated += 1
            assert _polygon(e1).distance(_polygon(e2)) > 0.0, (e1, e2)
        elif full[7] == 0:
            n_solved_disjoint_unseparated += 1
    assert n_separated > 500 and n_solved_disjoint_unseparated > 20, (n_separated, n_solved_disjoint_unseparated)


def test_the_separating_axes_see_a_gap_of_a_parallel_pair_down_to_the_margin():
    """Side by side, the minor axis separates a gap of 1e-6 W and no overlap at all."""
    from proliferate.contacts.ellipse import separated

    for gap, expected in ((1e-6, True), (-1e-6, False), (0.0, False)):
        e1 = _scalars((0.0, 0.0, 0.3, 4.0, 1.0))
        off = 1.0 + gap
        e2 = _scalars((-np.sin(0.3) * off, np.cos(0.3) * off, 0.3, 4.0, 1.0))
        assert separated(*e1, *e2) == expected, gap
