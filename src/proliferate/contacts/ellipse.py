"""Intersection points of two ellipse outlines, robust to the float64 floor.

Method (no quartic is ever solved):

1. Map ellipse 1 onto the unit circle (translate by its centre, rotate by ``-theta_1``,
   scale its axes to 1).  Ellipse 2 becomes the conic ``q(x) = (x-c)^T M (x-c) - 1``.
2. Evaluate ``q`` on the circle ``x = (cos t, sin t)``.  This is a trigonometric
   polynomial of degree two,

       f(t) = E + C cos t + D sin t + A cos 2t + B sin 2t,

   negative where the outline of ellipse 1 lies inside ellipse 2.  Its real roots are
   the intersection points.  ``f`` is periodic, so the number of sign changes around
   the circle is always even: an odd point count is impossible by construction.
3. Sample ``f`` and ``f'`` at 16 equally spaced angles.  Every sign change of ``f``
   brackets one root; an interval whose end values share a sign but whose slopes point
   towards zero at both ends may hide a dip, found as the root of ``f'`` and kept only
   if ``f`` there is negative beyond its rounding error bound.
4. Polish each bracketed root by safeguarded Halley steps on ``f`` (never leaving the
   bracket) from a close start (the root of the cubic Hermite interpolant of the
   samples' values and slopes; for a dip, the cubic Taylor model about its extremum),
   so each angle is good to about one ulp after one or two evaluations.
5. Chords are built in the circle frame from the half-angle identities
   ``x(t_b) - x(t_a) = 2 sin((t_b - t_a)/2) (-sin t_m, cos t_m)``, so a tiny chord keeps
   a direction accurate to the float64 floor.

A dip shallower than the error bound is treated as tangency (no points): the true
chord of such a configuration is below ~1e-8 of the size.
"""

import numpy as np
from .._numba import jit
from .frames import relative_pose, rotate

N_SAMPLES = 16
_T = np.arange(N_SAMPLES) * (2.0 * np.pi / N_SAMPLES)
_COS = np.cos(_T)
_SIN = np.sin(_T)
_COS2 = np.cos(2.0 * _T)
_SIN2 = np.sin(2.0 * _T)
_H = 2.0 * np.pi / N_SAMPLES
_EPS = np.finfo(np.float64).eps

# classification of a pair returned by ellipse_pair_geometry
DISJOINT = 0
CROSSING = 1
CONTAINED_1_IN_2 = 2
CONTAINED_2_IN_1 = 3


@jit(inline="always")
def _f(t, A, B, C, D, E):
    """f and its first three derivatives at t."""
    c = np.cos(t)
    s = np.sin(t)
    c2 = c * c - s * s
    s2 = 2.0 * s * c
    f = E + C * c + D * s + A * c2 + B * s2
    df = -C * s + D * c - 2.0 * A * s2 + 2.0 * B * c2
    d2f = -C * c - D * s - 4.0 * A * c2 - 4.0 * B * s2
    d3f = C * s - D * c + 8.0 * A * s2 - 8.0 * B * c2
    return f, df, d2f, d3f


# Below this angular span a chord's two ends are re-solved relative to the extremum
# between them, so that its midpoint and direction stay accurate to the float64 floor
# even when the ends themselves are ill-conditioned (near tangency).
CLOSE_PAIR_SPAN = 0.05


@jit(inline="always")
def _g(te, u, A, B, C, D):
    """f(te + u) - f(te) without cancellation (difference formulas), f'(te + u) and
    f''(te + u)."""
    su2 = np.sin(0.5 * u)
    su = np.sin(u)
    sh1 = np.sin(te + 0.5 * u)
    ch1 = np.cos(te + 0.5 * u)
    sh2 = np.sin(2.0 * te + u)
    ch2 = np.cos(2.0 * te + u)
    g = -2.0 * C * sh1 * su2 + 2.0 * D * ch1 * su2 - 2.0 * A * sh2 * su + 2.0 * B * ch2 * su
    t = te + u
    c = np.cos(t)
    s = np.sin(t)
    c2 = c * c - s * s
    s2 = 2.0 * s * c
    dg = -C * s + D * c - 2.0 * A * s2 + 2.0 * B * c2
    d2g = -C * c - D * s - 4.0 * A * c2 - 4.0 * B * s2
    return g, dg, d2g


# what _newton solves: f = 0, f' = 0, or f(te + u) - f(te) = target (for u)
ROOT, EXTREMUM, OFFSET = 0, 1, 2


@jit(inline="always")
def _residual(mode, t, A, B, C, D, E, te, target):
    """The function whose zero ``_newton`` seeks, and its first two derivatives."""
    if mode == OFFSET:
        g, dg, d2g = _g(te, t, A, B, C, D)
        return g - target, dg, d2g
    f, df, d2f, d3f = _f(t, A, B, C, D, E)
    if mode == ROOT:
        return f, df, d2f
    return df, d2f, d3f


@jit(inline="always")
def _third_derivative_bound(mode, A, B, C, D):
    """Bound on the third derivative of the residual ``mode`` (the k-th harmonic of f
    scales by k per derivative)."""
    if mode == EXTREMUM:
        return abs(C) + abs(D) + 16.0 * (abs(A) + abs(B))
    return abs(C) + abs(D) + 8.0 * (abs(A) + abs(B))


@jit(inline="always")
def _inverse_hermite_start(lo, hi, rlo, rhi, dlo, dhi):
    """Start for ``_newton``: the zero of the residual by cubic Hermite interpolation of
    its inverse (t as a function of r, with slopes 1/dlo, 1/dhi at the ends), a closed
    form that lands within ~h^4 of the root where regula falsi lands within ~h^2.  Only
    where the residual is monotone at both ends (slopes agree with the secant);
    otherwise the regula-falsi point.  Any start is safe: ``_newton`` keeps the bracket."""
    dr = rhi - rlo
    w = -rlo / dr
    secant = dr / (hi - lo)
    if not (dlo * secant > 0.0 and dhi * secant > 0.0):
        return lo + (hi - lo) * w
    w2 = w * w
    w3 = w2 * w
    return ((2.0 * w3 - 3.0 * w2 + 1.0) * lo + (3.0 * w2 - 2.0 * w3) * hi
            + (w3 - 2.0 * w2 + w) * dr / dlo + (w3 - w2) * dr / dhi)


@jit(inline="always")
def _hermite_value(s, f0, f1, m0, m1):
    """The cubic Hermite interpolant on [0, 1] (values f0, f1, scaled slopes m0, m1) at s."""
    s2 = s * s
    s3 = s2 * s
    return (2.0 * s3 - 3.0 * s2 + 1.0) * f0 + (s3 - 2.0 * s2 + s) * m0 + (3.0 * s2 - 2.0 * s3) * f1 + (s3 - s2) * m1


@jit(inline="always")
def _hermite_start(lo, hi, rlo, rhi, dlo, dhi):
    """Start for ``_newton``: a root of the cubic Hermite interpolant of the end values
    ``rlo``, ``rhi`` (opposite signs) and slopes ``dlo``, ``dhi``, by three safeguarded
    Newton steps on the cubic from the regula-falsi point (no trigonometry).  It lands
    within ~h^4 of the root where regula falsi lands within ~h^2; any start is safe,
    since ``_newton`` keeps the bracket."""
    h = hi - lo
    m0 = h * dlo
    m1 = h * dhi
    a = 0.0
    b = 1.0
    neg_a = rlo < 0.0
    s = rlo / (rlo - rhi)
    for _ in range(3):
        s2 = s * s
        p = _hermite_value(s, rlo, rhi, m0, m1)
        dp = 6.0 * (s2 - s) * (rlo - rhi) + (3.0 * s2 - 4.0 * s + 1.0) * m0 + (3.0 * s2 - 2.0 * s) * m1
        if (p < 0.0) == neg_a:
            a = s
        else:
            b = s
        sn = s - p / dp if dp != 0.0 else 0.5 * (a + b)
        s = sn if a < sn < b else 0.5 * (a + b)
    return lo + h * s


@jit(inline="always")
def _dip_root_offsets(fe, d2fe, d3fe):
    """Offsets (before, after) from an extremum te (value fe, f'' and f''' there) to the
    two roots of f, from its cubic Taylor model: fe + f'' u^2 / 2 + f''' u^3 / 6 = 0,
    i.e. u = u0 / sqrt(1 +- f''' u0 / (3 f'')) with u0 the parabola's sqrt(-2 fe / f'').
    NaN (no start) if the model has no such roots."""
    if not (fe * d2fe < 0.0):
        return np.nan, np.nan
    u0 = np.sqrt(-2.0 * fe / d2fe)
    c = d3fe * u0 / (3.0 * d2fe)
    before = u0 / np.sqrt(1.0 - c) if c < 1.0 else u0
    after = u0 / np.sqrt(1.0 + c) if c > -1.0 else u0
    return before, after


@jit()
def _newton(mode, lo, hi, rlo, rhi, A, B, C, D, E, te=0.0, target=0.0, start=np.nan):
    """Zero in [lo, hi] of the residual ``mode`` (values rlo, rhi of opposite sign at the
    ends), from ``start`` if given (else the regula-falsi point).

    Halley steps (third order; the residual's second derivative costs no trigonometry
    beyond its first), bisection whenever a step would leave the bracket.  Stops once the
    step, or the error left after it (``K |step|^3``, K bounded from f'' and a bound on
    f'''), is below about one ulp.  From the starts the callers give (an inverse Hermite
    interpolation, the parabola about an extremum, the roots already found) it takes
    one or two evaluations, where Newton from regula falsi took about seven
    (``tests/bench/root_polish.py``)."""
    neg_lo = rlo < 0.0
    t = start
    if not (t == t):
        t = lo + (hi - lo) * rlo / (rlo - rhi)
    if not (lo < t < hi):
        t = 0.5 * (lo + hi)
    ulps = 2.0 if mode == ROOT else 4.0
    m3 = _third_derivative_bound(mode, A, B, C, D)
    for _ in range(60):
        r, dr, d2r = _residual(mode, t, A, B, C, D, E, te, target)
        if r == 0.0:
            return t
        if (r < 0.0) == neg_lo:
            lo = t
        else:
            hi = t
        tol = ulps * _EPS * (abs(t) if mode == OFFSET else max(abs(t), 1.0))
        den = 2.0 * dr * dr - r * d2r
        if dr != 0.0 and den != 0.0:
            step = 2.0 * r * dr / den
            tn = t - step
            if tn == t:
                return t
            a = abs(step)
            k = (0.5 * d2r / dr) ** 2 + m3 / (6.0 * abs(dr))
            if (a <= tol or k * a * a * a <= 0.25 * tol) and lo <= tn <= hi:
                return tn
        else:
            tn = 0.5 * (lo + hi)
        if not (lo < tn < hi):
            tn = 0.5 * (lo + hi)
        if hi - lo <= tol:
            return tn
        t = tn
    return t


@jit()
def chord_midangle(ta, tb, A, B, C, D, E):
    """Mid-angle and half-span of the chord from root ``ta`` to the next root ``tb``.

    For short chords the ends are recomputed as ``te + u`` around the extremum ``te``
    of f between them, solving ``f(te + u) - f(te) = -f(te)`` with difference formulas:
    an error in ``f(te)`` moves both ends in opposite directions and leaves the midpoint
    untouched.
    """
    if tb < ta:
        tb += 2.0 * np.pi
    span = tb - ta
    if span >= CLOSE_PAIR_SPAN or span <= 0.0:
        return 0.5 * (ta + tb), 0.5 * span
    _fa, dfa, d2fa, _ = _f(ta, A, B, C, D, E)
    _fb, dfb, d2fb, _ = _f(tb, A, B, C, D, E)
    if not (dfa < 0.0 < dfb) and not (dfb < 0.0 < dfa):
        return 0.5 * (ta + tb), 0.5 * span
    te = _newton(EXTREMUM, ta, tb, dfa, dfb, A, B, C, D, E,
                 start=_inverse_hermite_start(ta, tb, dfa, dfb, d2fa, d2fb))
    fe, _d, _d2, _d3 = _f(te, A, B, C, D, E)
    if not (fe < 0.0):
        # a dip decided by refined_f that the coefficients round to the wrong side: its
        # ends are already placed symmetrically about the extremum
        return 0.5 * (ta + tb), 0.5 * span
    target = -fe
    lo = ta - te - 0.5 * span
    hi = tb - te + 0.5 * span
    # g - target is positive outside the chord and equals -target at u = 0
    glo, _dg, _d2g = _g(te, lo, A, B, C, D)
    ghi, _dg, _d2g = _g(te, hi, A, B, C, D)
    # the roots found already are the starts: only the formulas differ
    um = _newton(OFFSET, lo, 0.0, glo - target, -target, A, B, C, D, E, te, target, ta - te)
    up = _newton(OFFSET, 0.0, hi, -target, ghi - target, A, B, C, D, E, te, target, tb - te)
    return te + 0.5 * (um + up), 0.5 * (up - um)


@jit(inline="always")
def _two_sum(a, b):
    s = a + b
    bb = s - a
    return s, (a - (s - bb)) + (b - bb)


@jit(inline="always")
def _split(a):
    t = 134217729.0 * a  # 2^27 + 1 (Dekker)
    hi = t - (t - a)
    return hi, a - hi


@jit(inline="always")
def _two_prod(a, b):
    p = a * b
    ah, al = _split(a)
    bh, bl = _split(b)
    return p, ((ah * bh - p) + ah * bl + al * bh) + al * bl


@jit(inline="always")
def _dd_add(ah, al, bh, bl):
    s, e = _two_sum(ah, bh)
    e += al + bl
    return _two_sum(s, e)


@jit(inline="always")
def _dd_mul(ah, al, bh, bl):
    p, e = _two_prod(ah, bh)
    e += ah * bl + al * bh
    return _two_sum(p, e)


@jit(inline="always")
def _dd_mul_d(ah, al, b):
    p, e = _two_prod(ah, b)
    e += al * b
    return _two_sum(p, e)


@jit()
def refined_f(t, pose):
    """Sign-exact evaluation of f at one angle, for dips that the coefficients' rounding
    cannot decide: ``g = a2^2 b2^2 f`` straight from the inputs in double-double
    arithmetic (no cancelling coefficients).  Returns ``(f, error bound of f)``; the bound
    is the move of g when the point (cos t, sin t) is off the unit circle by its rounding.

    ``pose = (x1, y1, c1, s1, a1, b1, x2, y2, c2, s2, a2, b2)``.
    """
    x1, y1, c1, s1, a1, b1, x2, y2, c2, s2, a2, b2 = pose
    ct = np.cos(t)
    st = np.sin(t)
    exh, exl = _two_prod(a1, ct)
    eyh, eyl = _two_prod(b1, st)
    # P - X2 = (X1 - X2) + R1 (ex, ey)
    wxh, wxl = _two_sum(x1, -x2)
    wyh, wyl = _two_sum(y1, -y2)
    ah, al = _dd_mul_d(exh, exl, c1)
    bh, bl = _dd_mul_d(eyh, eyl, -s1)
    dxh, dxl = _dd_add(wxh, wxl, ah, al)
    dxh, dxl = _dd_add(dxh, dxl, bh, bl)
    ah, al = _dd_mul_d(exh, exl, s1)
    bh, bl = _dd_mul_d(eyh, eyl, c1)
    dyh, dyl = _dd_add(wyh, wyl, ah, al)
    dyh, dyl = _dd_add(dyh, dyl, bh, bl)
    # components along and across ellipse 2's axis
    ah, al = _dd_mul_d(dxh, dxl, c2)
    bh, bl = _dd_mul_d(dyh, dyl, s2)
    duh, dul = _dd_add(ah, al, bh, bl)
    ah, al = _dd_mul_d(dxh, dxl, -s2)
    bh, bl = _dd_mul_d(dyh, dyl, c2)
    dvh, dvl = _dd_add(ah, al, bh, bl)
    a2h, a2l = _two_prod(a2, a2)
    b2h, b2l = _two_prod(b2, b2)
    uh, ul = _dd_mul(duh, dul, duh, dul)
    uh, ul = _dd_mul(uh, ul, b2h, b2l)
    vh, vl = _dd_mul(dvh, dvl, dvh, dvl)
    vh, vl = _dd_mul(vh, vl, a2h, a2l)
    ph, pl = _dd_mul(a2h, a2l, b2h, b2l)
    gh, gl = _dd_add(uh, ul, vh, vl)
    gh, gl = _dd_add(gh, gl, -ph, -pl)
    g = gh + gl
    grad = 2.0 * np.sqrt((duh * b2 * b2) ** 2 + (dvh * a2 * a2) ** 2)
    err = 4.0 * _EPS * max(a1, b1) * grad + 64.0 * _EPS * _EPS * (ph + uh + vh)
    return g / ph, err / ph


@jit()
def circle_frame_coefficients(x1, y1, c1, s1, a1, b1, x2, y2, c2, s2, a2, b2):
    """Coefficients (A, B, C, D, E), error bound of f, and the centre of 2 in circle frame.

    Ellipse i: centre (xi, yi), axis (ci, si) = (cos, sin) of theta_i, semi-axis ai along
    the axis and bi across it.
    """
    dxr, dyr, ux, uy = relative_pose(x1, y1, c1, s1, x2, y2, c2, s2)
    ia = 1.0 / (a2 * a2)
    ib = 1.0 / (b2 * b2)
    m11 = a1 * a1 * (ux * ux * ia + uy * uy * ib)
    m12 = a1 * b1 * (ux * uy * (ia - ib))
    m22 = b1 * b1 * (uy * uy * ia + ux * ux * ib)
    qx = dxr / a1
    qy = dyr / b1
    A = 0.5 * (m11 - m22)
    B = m12
    C = -2.0 * (m11 * qx + m12 * qy)
    D = -2.0 * (m12 * qx + m22 * qy)
    t1 = m11 * qx * qx
    t2 = 2.0 * m12 * qx * qy
    t3 = m22 * qy * qy
    E = 0.5 * (m11 + m22) + t1 + t2 + t3 - 1.0
    scale = abs(A) + abs(B) + abs(C) + abs(D) + 0.5 * (m11 + m22) + t1 + abs(t2) + t3 + 1.0
    err = 32.0 * _EPS * scale
    return A, B, C, D, E, err, qx, qy


@jit(inline="always")
def _hermite_excludes_dip(f0, f1, df0, df1, sg, bound):
    """True if f keeps the sign ``sg`` over one sample interval, proven from its end
    values and slopes: the Hermite cubic through them stays beyond ``bound`` (its
    interpolation error, max|f''''| h^4 / 384, plus rounding) from zero.  A far sharper
    test than the curvature bound (the error shrinks as h^4, not h^2): most candidate
    dips of touching pairs end here, before any root search."""
    m0 = _H * df0
    m1 = _H * df1
    a2 = 6.0 * (f0 - f1) + 3.0 * (m0 + m1)
    a1 = -6.0 * (f0 - f1) - 4.0 * m0 - 2.0 * m1
    a0 = m0
    low = min(sg * f0, sg * f1)
    if a2 != 0.0:
        disc = a1 * a1 - 4.0 * a2 * a0
        if disc >= 0.0:
            r = np.sqrt(disc)
            for s in ((-a1 - r) / (2.0 * a2), (-a1 + r) / (2.0 * a2)):
                if 0.0 < s < 1.0:
                    low = min(low, sg * _hermite_value(s, f0, f1, m0, m1))
    elif a1 != 0.0:
        s = -a0 / a1
        if 0.0 < s < 1.0:
            low = min(low, sg * _hermite_value(s, f0, f1, m0, m1))
    return low > bound


@jit(inline="always")
def _sample_d2f(k, A, B, C, D):
    """f'' at the k-th sample angle (k taken modulo N_SAMPLES), from the tables."""
    k %= N_SAMPLES
    return -C * _COS[k] - D * _SIN[k] - 4.0 * A * _COS2[k] - 4.0 * B * _SIN2[k]


@jit(inline="always")  # inlined into shapes.ellipse.pair: forces.ellipse_pair_force says why
def circle_frame_roots(A, B, C, D, E, err, roots, entering, pose):
    """Roots of f on [0, 2pi), sorted, into ``roots``; ``entering[k]`` is True where the
    outline of ellipse 1 enters ellipse 2 (f turns negative).  Returns the count (0, 2, 4)
    and whether f was negative at every sample (ellipse 1 possibly inside 2).  A dip
    whose depth is within the rounding of the coefficients is decided by
    :func:`refined_f` at its extremum (``pose``: the pair's inputs)."""
    n = 0
    # bound on |f''|: deviation from the chord over one interval is at most M h^2 / 8
    bow = (abs(C) + abs(D) + 4.0 * abs(A) + 4.0 * abs(B)) * _H * _H / 8.0
    # bound on |f - Hermite cubic| over one interval (max|f''''| h^4 / 384) plus rounding
    hermite_error = (abs(C) + abs(D) + 16.0 * (abs(A) + abs(B))) * _H ** 4 / 384.0 + err
    f_first = E + C + A  # t = 0
    df_first = D + 2.0 * B
    f0 = f_first
    df0 = df_first
    all_neg = f0 < 0.0
    for k in range(N_SAMPLES):
        if k + 1 < N_SAMPLES:
            c = _COS[k + 1]
            s = _SIN[k + 1]
            c2 = _COS2[k + 1]
            s2 = _SIN2[k + 1]
            f1 = E + C * c + D * s + A * c2 + B * s2
            df1 = -C * s + D * c - 2.0 * A * s2 + 2.0 * B * c2
            if f1 >= 0.0:
                all_neg = False
        else:
            f1 = f_first
            df1 = df_first
        t0 = _T[k]
        t1 = t0 + _H
        fa = f0
        dfa = df0
        f0 = f1
        df0 = df1
        in0 = fa < 0.0
        in1 = f1 < 0.0
        if in0 != in1:
            if n < 6:
                roots[n] = _newton(ROOT, t0, t1, fa, f1, A, B, C, D, E,
                                   start=_hermite_start(t0, t1, fa, f1, dfa, df1))
                entering[n] = in1
            n += 1
            continue
        sg = -1.0 if in0 else 1.0
        # a dip towards zero needs slopes pointing at zero at both ends ...
        if not (sg * dfa < 0.0 and sg * df1 > 0.0):
            continue
        # ... and end values close enough to zero for the curvature to reach it
        if min(sg * fa, sg * f1) > bow:
            continue
        if _hermite_excludes_dip(fa, f1, dfa, df1, sg, hermite_error):
            continue
        te = _newton(EXTREMUM, t0, t1, dfa, df1, A, B, C, D, E,
                     start=_inverse_hermite_start(t0, t1, dfa, df1, _sample_d2f(k, A, B, C, D),
                                                  _sample_d2f(k + 1, A, B, C, D)))
        fe, _dfe, d2fe, d3fe = _f(te, A, B, C, D, E)
        if not (sg * fe < -err) and abs(fe) <= err:
            # too shallow for the coefficients: decide from the inputs; the chord is then
            # far below the angular span at which the parabola around te is exact
            fr, fr_err = refined_f(te, pose)
            if sg * fr < -fr_err and sg * d2fe > 0.0:
                if n < 5:
                    u = np.sqrt(2.0 * (-sg * fr) / (sg * d2fe))
                    roots[n] = te - u
                    entering[n] = not in0
                    roots[n + 1] = te + u
                    entering[n + 1] = in0
                n += 2
            continue
        if sg * fe < -err:
            if n < 5:
                before, after = _dip_root_offsets(fe, d2fe, d3fe)
                roots[n] = _newton(ROOT, t0, te, fa, fe, A, B, C, D, E, start=te - before)
                entering[n] = not in0
                roots[n + 1] = _newton(ROOT, te, t1, fe, f1, A, B, C, D, E, start=te + after)
                entering[n + 1] = in0
            n += 2
    if n > 6:
        n = 6  # cannot happen for a degree-2 trigonometric polynomial; guard the buffers
    # Rounding noise can at worst add pairs of roots that lie within ~sqrt(err) of each
    # other; drop the closest neighbouring pair until at most four remain.
    while n > 4:
        jbest = 0
        gbest = np.inf
        for j in range(n):
            jn = j + 1 if j + 1 < n else 0
            gap = roots[jn] - roots[j]
            if gap < 0.0:
                gap += 2.0 * np.pi
            if gap < gbest:
                gbest = gap
                jbest = j
        jn = jbest + 1 if jbest + 1 < n else 0
        m = 0
        for j in range(n):
            if j != jbest and j != jn:
                roots[m] = roots[j]
                entering[m] = entering[j]
                m += 1
        n = m
    return n, all_neg


# relative margin of the separating-axis test: a pair it calls separated has a gap of at
# least ~1e-9 of its size, far above where the root finder could see a crossing (its
# error bound on f is ~1e-14), so skipping the solve cannot change a result
_SEPARATION_MARGIN = 1e-9


@jit(inline="always")
def _support(c, s, a, b, ux, uy):
    """Support half-width of an ellipse (axis (c, s), semi-axes a along, b across) along
    the direction (ux, uy), scaled by its length."""
    along = ux * c + uy * s
    across = uy * c - ux * s
    return np.sqrt(a * a * along * along + b * b * across * across)


@jit(inline="always")
def _separates(wx, wy, ux, uy, c1, s1, a1, b1, c2, s2, a2, b2):
    reach = _support(c1, s1, a1, b1, ux, uy) + _support(c2, s2, a2, b2, ux, uy)
    return abs(wx * ux + wy * uy) > reach * (1.0 + _SEPARATION_MARGIN)


@jit()
def separated(x1, y1, c1, s1, a1, b1, x2, y2, c2, s2, a2, b2):
    """True if one of five axes (the line of centres, both axes of both ellipses)
    separates the two ellipses: a proof that they are disjoint, at ~20 flops instead of
    a root search.  False says nothing (the pair may still be disjoint)."""
    wx = x2 - x1
    wy = y2 - y1
    return (_separates(wx, wy, wx, wy, c1, s1, a1, b1, c2, s2, a2, b2)
            or _separates(wx, wy, -s1, c1, c1, s1, a1, b1, c2, s2, a2, b2)
            or _separates(wx, wy, -s2, c2, c1, s1, a1, b1, c2, s2, a2, b2)
            or _separates(wx, wy, c1, s1, c1, s1, a1, b1, c2, s2, a2, b2)
            or _separates(wx, wy, c2, s2, c1, s1, a1, b1, c2, s2, a2, b2))


@jit(inline="always")  # inlined into shapes.ellipse.pair: forces.ellipse_pair_force says why
def ellipse_pair_geometry(x1, y1, c1, s1, a1, b1, x2, y2, c2, s2, a2, b2, roots, entering):
    """Classify the pair and find the intersection angles on ellipse 1.

    Returns (kind, n_points, A, B, C, D, E) with ``kind`` one of DISJOINT, CROSSING,
    CONTAINED_1_IN_2, CONTAINED_2_IN_1; ``roots[:n_points]`` hold the angles (circle
    frame of ellipse 1).  A coincident pair (f within rounding of zero everywhere) is
    reported as CONTAINED_2_IN_1.
    """
    A, B, C, D, E, err, qx, qy = circle_frame_coefficients(
        x1, y1, c1, s1, a1, b1, x2, y2, c2, s2, a2, b2
    )
    n, all_neg = circle_frame_roots(A, B, C, D, E, err, roots, entering,
                                    (x1, y1, c1, s1, a1, b1, x2, y2, c2, s2, a2, b2))
    kind = DISJOINT
    if n > 0:
        kind = CROSSING
    elif abs(A) + abs(B) + abs(C) + abs(D) + abs(E) <= err:
        kind = CONTAINED_2_IN_1
    elif all_neg:
        kind = CONTAINED_1_IN_2
    elif qx * qx + qy * qy < 1.0:
        kind = CONTAINED_2_IN_1
    return kind, n, A, B, C, D, E


@jit(inline="always")
def solve_in_first_frame(a1, b1, a2, b2):
    """Whether a pair is solved in the circle frame of ellipse 1: the smaller (by area)
    of the two, ties to the first.  In the frame of the larger one a small ellipse is a
    conic with large coefficients that cancel to a tiny f near the outline, so a chord
    of ~1e-7 of the size drowns in the rounding of f; in its own frame it does not."""
    return a1 * b1 <= a2 * b2


@jit(inline="always")
def swapped_kind(kind):
    """The kind of the pair (2, 1) given that of (1, 2)."""
    if kind == CONTAINED_1_IN_2:
        return CONTAINED_2_IN_1
    if kind == CONTAINED_2_IN_1:
        return CONTAINED_1_IN_2
    return kind


@jit(inline="always")
def circle_to_world_offset(c1, s1, a1, b1, u, v):
    """Vector (u, v) of ellipse 1's circle frame, mapped to the world (no translation)."""
    return rotate(c1, s1, a1 * u, b1 * v)


@jit()
def _intersections_kernel(x1, y1, t1, a1, b1, x2, y2, t2, a2, b2):
    """World points, solved in the smaller ellipse's frame, ordered counter-clockwise
    along ellipse 1 from its angle 0."""
    if solve_in_first_frame(a1, b1, a2, b2):
        return _points_on_first(x1, y1, t1, a1, b1, x2, y2, t2, a2, b2)
    pts = _points_on_first(x2, y2, t2, a2, b2, x1, y1, t1, a1, b1)
    c1 = np.cos(t1)
    s1 = np.sin(t1)
    ang = np.empty(pts.shape[0])
    for k in range(pts.shape[0]):
        dx = pts[k, 0] - x1
        dy = pts[k, 1] - y1
        ang[k] = np.arctan2((-s1 * dx + c1 * dy) / b1, (c1 * dx + s1 * dy) / a1) % (2.0 * np.pi)
    return pts[np.argsort(ang)]


@jit()
def _points_on_first(x1, y1, t1, a1, b1, x2, y2, t2, a2, b2):
    """World points, solved in ellipse 1's circle frame, in its angle order."""
    roots = np.empty(6)
    entering = np.empty(6, dtype=np.bool_)
    c1 = np.cos(t1)
    s1 = np.sin(t1)
    kind, n, _A, _B, _C, _D, _E = ellipse_pair_geometry(
        x1, y1, c1, s1, a1, b1, x2, y2, np.cos(t2), np.sin(t2), a2, b2, roots, entering
    )
    out = np.empty((n, 2))
    for k in range(n):
        ox, oy = circle_to_world_offset(c1, s1, a1, b1, np.cos(roots[k]), np.sin(roots[k]))
        out[k, 0] = x1 + ox
        out[k, 1] = y1 + oy
    return out


def _semi_axes(p):
    """(x, y, theta, a, b) of a particle tuple (x, y, theta, length, width); halving is
    exact in binary, so nothing is lost."""
    x, y, t, length, width = (float(v) for v in p)
    return x, y, t, 0.5 * length, 0.5 * width


def ellipse_crossings(p1, p2):
    """Points where two ellipse outlines cross.

    ``p = (x, y, theta, length, width)`` as every particle of the contact API: centre,
    axis angle, the axis ``length = 2a`` along ``theta`` and ``width = 2b`` across.
    Returns a float64 array of shape ``(k, 2)``, ``k`` in {0, 2, 4}, ordered
    counter-clockwise along the outline of ``p1``.
    """
    x1, y1, t1, a1, b1 = _semi_axes(p1)
    x2, y2, t2, a2, b2 = _semi_axes(p2)
    if min(a1, b1, a2, b2) <= 0.0:
        raise ValueError("ellipse length and width (twice the semi-axes) must be positive")
    return _intersections_kernel(x1, y1, t1, a1, b1, x2, y2, t2, a2, b2)
