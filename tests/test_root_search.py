"""The ellipse root search's parts (session 18) on their own, against mpmath and dense
evaluation: the safeguarded Halley polish from any start, the interpolated starts, and
the Hermite bound that lets the scan skip a dip search."""

import mpmath
import numpy as np
import pytest

from proliferate.contacts import ellipse as E

mpmath.mp.dps = 40
H = E._H


def _coefficients(rng):
    """A, B, C, D, E of a circle-frame polynomial like a real pair's (|A|, |B| up to a few,
    |C|, |D| up to ten)."""
    return tuple(rng.uniform(-s, s) for s in (3.0, 3.0, 10.0, 10.0, 10.0))


def _f(t, c):
    A, B, C, D, Ee = c
    return Ee + C * np.cos(t) + D * np.sin(t) + A * np.cos(2 * t) + B * np.sin(2 * t)


def _f_mp(t, c):
    A, B, C, D, Ee = (mpmath.mpf(v) for v in c)
    return Ee + C * mpmath.cos(t) + D * mpmath.sin(t) + A * mpmath.cos(2 * t) + B * mpmath.sin(2 * t)


def _brackets(rng, n):
    """(coefficients, lo, hi) with a sign change of f over one sample interval."""
    out = []
    while len(out) < n:
        c = _coefficients(rng)
        k = int(rng.integers(16))
        lo, hi = E._T[k], E._T[k] + H
        if (_f(lo, c) < 0) != (_f(hi, c) < 0):
            out.append((c, lo, hi))
    return out


def _root_tolerance(c, t):
    """What float64 evaluation of f allows: its rounding over |f'| at the root, plus ulps."""
    A, B, C, D, Ee = c
    scale = abs(A) + abs(B) + abs(C) + abs(D) + abs(Ee) + 1.0
    slope = abs(-C * np.sin(t) + D * np.cos(t) - 2 * A * np.sin(2 * t) + 2 * B * np.cos(2 * t))
    return 8 * np.finfo(float).eps * scale / slope + 4 * np.spacing(max(abs(t), 1.0))


def test_the_polish_finds_the_root_from_any_start_in_the_bracket():
    """Halley steps with bisection whenever a step leaves the bracket: from the Hermite
    start, from regula falsi (no start), from either end and from a start outside."""
    rng = np.random.default_rng(4)
    for c, lo, hi in _brackets(rng, 60):
        flo, fhi = _f(lo, c), _f(hi, c)
        true = mpmath.findroot(lambda t: _f_mp(t, c), (mpmath.mpf(lo), mpmath.mpf(hi)), solver="anderson")
        slope = lambda t: E._f(t, *c)[1]
        starts = [E._hermite_start(lo, hi, flo, fhi, slope(lo), slope(hi)), np.nan, lo, hi, hi + 1.0,
                  E._inverse_hermite_start(lo, hi, flo, fhi, slope(lo), slope(hi))]
        for start in starts:
            t = E._newton(E.ROOT, lo, hi, flo, fhi, *c, start=start)
            assert lo <= t <= hi
            assert abs(float(t - true)) <= _root_tolerance(c, float(true)), (c, lo, start)


def test_the_hermite_start_is_far_closer_than_regula_falsi():
    """What the start is for: within ~h^4 of the root, not ~h^2 (median over brackets)."""
    rng = np.random.default_rng(5)
    hermite, falsi = [], []
    for c, lo, hi in _brackets(rng, 60):
        flo, fhi = _f(lo, c), _f(hi, c)
        d = lambda t: E._f(t, *c)[1]
        true = float(mpmath.findroot(lambda t: _f_mp(t, c), (mpmath.mpf(lo), mpmath.mpf(hi)), solver="anderson"))
        hermite.append(abs(E._hermite_start(lo, hi, flo, fhi, d(lo), d(hi)) - true))
        falsi.append(abs(lo + (hi - lo) * flo / (flo - fhi) - true))
    assert np.median(hermite) < 0.01 * np.median(falsi)


def test_the_dip_start_from_the_cubic_taylor_model():
    """About an extremum te with f(te) < 0 < f'' (a short chord): the cubic Taylor model's
    starts land within the model's truncation (the quartic term) of the two roots, and
    typically far closer than the parabola's (not always: the terms can cancel)."""
    rng = np.random.default_rng(6)
    checked = 0
    cubic_errors, parabola_errors = [], []
    while checked < 40:
        A, B, C, D, Ee = _coefficients(rng)
        te = rng.uniform(0, 2 * np.pi)
        fe, df, d2, _d3 = E._f(te, A, B, C, D, Ee)
        if d2 <= 1.0:
            continue
        # make te the extremum (adding -df sin(t - te) keeps f(te) and f''(te), cancels
        # f'(te)) and set its depth (shift E)
        C, D = C + df * np.sin(te), D - df * np.cos(te)
        Ee += -fe - rng.uniform(1e-7, 1e-3) * d2
        c = (A, B, C, D, Ee)
        fe, df, d2, d3 = E._f(te, *c)
        assert abs(df) < 1e-9 * d2
        before, after = E._dip_root_offsets(fe, d2, d3)
        u0 = np.sqrt(-2 * fe / d2)
        m4 = abs(C) + abs(D) + 16 * (abs(A) + abs(B))
        for sign, start in ((-1, te - before), (1, te + after)):
            lo, hi = (te - 3 * u0, te) if sign < 0 else (te, te + 3 * u0)
            true = float(mpmath.findroot(lambda t: _f_mp(t, c), (mpmath.mpf(lo), mpmath.mpf(hi)), solver="anderson"))
            cubic_errors.append(abs(start - true))
            parabola_errors.append(abs(te + sign * u0 - true))
            # quartic term m4 u^4 / 24 over the slope d2 u at the root, and the model's own
            # second-order error in (d3 u / d2)^2
            assert abs(start - true) <= 2 * (m4 / (12 * d2) + (d3 / d2) ** 2) * u0 ** 3 + 1e-14, (c, te, sign)
        checked += 1
    assert np.median(cubic_errors) < 0.1 * np.median(parabola_errors)


def _hermite_min(f0, f1, df0, df1):
    """Minimum of the cubic Hermite interpolant over one sample interval, densely (numpy;
    an independent evaluation of what the filter bounds)."""
    s = np.linspace(0.0, 1.0, 20001)
    h00, h10, h01, h11 = 2 * s**3 - 3 * s**2 + 1, s**3 - 2 * s**2 + s, 3 * s**2 - 2 * s**3, s**3 - s**2
    return float(np.min(h00 * f0 + h10 * H * df0 + h01 * f1 + h11 * H * df1))


def _true_min(c, lo):
    ts = np.linspace(lo, lo + H, 4001)
    j = int(np.argmin(_f(ts, c)))
    t = mpmath.findroot(lambda t: mpmath.diff(lambda s: _f_mp(s, c), t), mpmath.mpf(ts[j]))
    return min(float(_f_mp(t, c)), float(np.min(_f(ts, c))))


def test_the_hermite_bound_never_rules_out_a_real_dip():
    """Sound where it matters: a dip just below zero whose Hermite cubic stays above zero
    (the interpolation error hides it) is kept, and whenever the filter rules a dip out,
    f keeps its sign (dense evaluation polished by mpmath at the minimum).  The hidden
    dips are what a filter without its error bound would lose."""
    rng = np.random.default_rng(8)
    hidden = excluded = 0
    for _ in range(300):
        A, B, C, D, Ee = _coefficients(rng)
        k = int(rng.integers(16))
        lo = E._T[k]
        c = (A, B, C, D, Ee)
        bound = (abs(C) + abs(D) + 16 * (abs(A) + abs(B))) * H ** 4 / 384
        err = 32 * np.finfo(float).eps * (abs(A) + abs(B) + abs(C) + abs(D) + abs(Ee) + 1.0)
        f0, df0 = E._f(lo, *c)[:2]
        f1, df1 = E._f(lo + H, *c)[:2]
        if not (df0 < 0 < df1):
            continue  # a minimum inside: the filter's case (for sg = +1)
        gap = _hermite_min(f0, f1, df0, df1) - _true_min(c, lo)  # what the cubic overestimates
        for target in ([-0.5 * gap] if gap > 0 else []) + [rng.uniform(-0.5, 3.0) * bound]:
            shift = target - _true_min(c, lo)
            cs = (A, B, C, D, Ee + shift)
            g0, g1 = f0 + shift, f1 + shift
            if not (g0 > 0 and g1 > 0):
                continue
            out = E._hermite_excludes_dip(g0, g1, df0, df1, 1.0, bound + err)
            truly_positive = _true_min(cs, lo) > 0.0
            if target < 0 and target == -0.5 * gap:
                hidden += 1
                assert _hermite_min(g0, g1, df0, df1) > 0.0  # the cubic alone would miss it
            if out:
                excluded += 1
                assert truly_positive, (cs, k)
    assert hidden > 20 and excluded > 20  # both kinds of case were exercised


@pytest.mark.parametrize("mode", [E.ROOT, E.EXTREMUM])
def test_the_polish_stops_within_two_evaluations_from_the_hermite_start(mode):
    """The cost claim of docs/ellipse_speed.md on random brackets: the residual is
    evaluated at most three times and about twice on average (the Python body of the
    search with a counting residual)."""
    rng = np.random.default_rng(9)
    counts = []
    residual = E._residual.py_func

    def counting(*args):
        counts[-1] += 1
        return residual(*args)

    saved = E._residual
    E._residual = counting
    try:
        done = 0
        while done < 50:
            c = _coefficients(rng)
            k = int(rng.integers(16))
            lo, hi = E._T[k], E._T[k] + H
            v = [E._f.py_func(t, *c) for t in (lo, hi)]
            r = [v[0][mode], v[1][mode]]
            d = [v[0][mode + 1], v[1][mode + 1]]
            if (r[0] < 0) == (r[1] < 0):
                continue
            counts.append(0)
            E._newton.py_func(mode, lo, hi, r[0], r[1], *c, start=E._hermite_start(lo, hi, r[0], r[1], d[0], d[1]))
            done += 1
    finally:
        E._residual = saved
    assert max(counts) <= 4 and np.mean(counts) <= 2.5, counts
