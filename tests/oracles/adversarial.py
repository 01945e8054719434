"""Adversarial ellipse pairs and the naive quartic solver they defeat.

Used by the tests (against a high-precision reference) and by the speed/accuracy study
(failure rate per category against nanoseconds per pair).  The cases come out as the
contact API takes particles, ``(x, y, theta, length, width)``
(:func:`proliferate.contacts.ellipse_crossings`); inside, the generators think in
semi-axes ``(cx, cy, a, b, theta)`` (``semi_axes`` / ``particle`` convert, exactly).
"""

import numpy as np

CATEGORIES = (
    "tangent_overlap",  # external overlaps 1e-3 .. 1e-12 of the size
    "tangent_gap",  # small gaps 1e-3 .. 1e-12
    "nearly_identical",
    "circles",
    "circles_same_x",  # two intersection points sharing an x coordinate
    "contained",
    "poking_out",  # a small ellipse inside a large one, out through a chord 1e-8 .. 1e-5
    "crossing4",  # aspect ratios to 1:10, four points
    "far_from_origin",  # centres 1e2 .. 1e5 away
    "daughters_touching",  # the two halves of a divided particle, exactly touching
    "daughters_grown",  # ... grown by up to 1e-8
    "generic",
)


def particle(e):
    """(x, y, theta, length, width) of semi-axes form (cx, cy, a, b, theta)."""
    cx, cy, a, b, t = (float(v) for v in e)
    return cx, cy, t, 2.0 * a, 2.0 * b


def semi_axes(p):
    """(cx, cy, a, b, theta) of a particle tuple (x, y, theta, length, width)."""
    x, y, t, length, width = (float(v) for v in p)
    return x, y, 0.5 * length, 0.5 * width, t


def _rot(t):
    return np.array([[np.cos(t), -np.sin(t)], [np.sin(t), np.cos(t)]])


def _point_with_normal(a, b, theta, normal):
    """Point on the ellipse (centred at 0) whose outward normal is ``normal``."""
    nl = _rot(-theta) @ normal
    p = np.array([a * a * nl[0], b * b * nl[1]]) / np.sqrt(a * a * nl[0] ** 2 + b * b * nl[1] ** 2)
    return _rot(theta) @ p


def _random_ellipse(rng, aspect_max=3.0):
    a = rng.uniform(0.3, 1.0)
    b = a / rng.uniform(1.0, aspect_max)
    if rng.random() < 0.5:
        a, b = b, a
    return a, b, rng.uniform(0, 2 * np.pi)


def _tangent_pair(rng, offset):
    """Externally tangent pair, then moved by ``offset`` along the normal (<0: overlap)."""
    a1, b1, t1 = _random_ellipse(rng)
    a2, b2, t2 = _random_ellipse(rng)
    s = rng.uniform(0, 2 * np.pi)
    p = _rot(t1) @ np.array([a1 * np.cos(s), b1 * np.sin(s)])
    # outward normal of ellipse 1 at p
    nl = np.array([np.cos(s) / a1, np.sin(s) / b1])
    n = _rot(t1) @ (nl / np.linalg.norm(nl))
    q = _point_with_normal(a2, b2, t2, -n)
    c2 = p - q + offset * n
    return (0.0, 0.0, a1, b1, t1), (c2[0], c2[1], a2, b2, t2)


def _curvature(a, b, s):
    """Curvature of the ellipse (a cos s, b sin s) at parameter s."""
    return a * b / (a * a * np.sin(s) ** 2 + b * b * np.cos(s) ** 2) ** 1.5


def _poking_pair(rng):
    """A small ellipse internally tangent to a large one, then moved out along the
    normal so that the outlines cross over a chord of 1e-8 .. 1e-5 of the large size
    (sagitta from the two curvatures); the small one comes first in the pair."""
    while True:
        a2, b2, t2 = _random_ellipse(rng)
        big = max(a2, b2)
        a1, b1, t1 = _random_ellipse(rng)
        scale = 10.0 ** rng.uniform(-1.3, -0.3) * big / max(a1, b1)
        a1, b1 = a1 * scale, b1 * scale
        s = rng.uniform(0, 2 * np.pi)
        p = _rot(t2) @ np.array([a2 * np.cos(s), b2 * np.sin(s)])
        nl = np.array([np.cos(s) / a2, np.sin(s) / b2])
        n = _rot(t2) @ (nl / np.linalg.norm(nl))
        q = _point_with_normal(a1, b1, t1, n)
        ql = _rot(-t1) @ q
        k1 = _curvature(a1, b1, np.arctan2(ql[1] / b1, ql[0] / a1))
        k2 = _curvature(a2, b2, s)
        if k1 > 1.5 * k2:  # curved clearly more strongly: a clean two-point crossing
            chord = 10.0 ** rng.uniform(-8, -5) * big
            c1 = p - q + (0.5 * chord) ** 2 * (k1 - k2) / 2 * n
            return (c1[0], c1[1], a1, b1, t1), (0.0, 0.0, a2, b2, t2)


def generate_cases(category, n, seed=0):
    """``n`` ellipse pairs of one category, from a seeded generator; list of (e1, e2)."""
    if category not in CATEGORIES:
        raise ValueError(f"unknown category {category!r}; allowed: {', '.join(CATEGORIES)}")
    rng = np.random.default_rng([seed, CATEGORIES.index(category)])
    cases = []
    for k in range(n):
        if category in ("tangent_overlap", "tangent_gap"):
            mag = 10.0 ** rng.uniform(-12, -3)
            e1, e2 = _tangent_pair(rng, -mag if category == "tangent_overlap" else mag)
        elif category == "nearly_identical":
            a, b, t = _random_ellipse(rng)
            rel = 10.0 ** rng.uniform(-10, -6)
            e1 = (0.0, 0.0, a, b, t)
            e2 = (
                rel * rng.normal() * a,
                rel * rng.normal() * a,
                a * (1 + rel * rng.normal()),
                b * (1 + rel * rng.normal()),
                t + rel * rng.normal(),
            )
        elif category == "circles":
            r1, r2 = rng.uniform(0.3, 1.0, 2)
            d = rng.uniform(abs(r1 - r2) * 1.01, (r1 + r2) * 0.99)
            phi = rng.uniform(0, 2 * np.pi)
            e1 = (0.0, 0.0, r1, r1, rng.uniform(0, 2 * np.pi))
            e2 = (d * np.cos(phi), d * np.sin(phi), r2, r2, rng.uniform(0, 2 * np.pi))
        elif category == "circles_same_x":
            r1, r2 = rng.uniform(0.3, 1.0, 2)
            d = rng.uniform(abs(r1 - r2) * 1.01, (r1 + r2) * 0.99)
            x0 = rng.uniform(-5, 5)
            y0 = rng.uniform(-5, 5)
            e1 = (x0, y0, r1, r1, 0.0)
            e2 = (x0, y0 + d, r2, r2, 0.0) if k % 2 else (x0 + d, y0, r2, r2, 0.0)
        elif category == "contained":
            a, b, t = _random_ellipse(rng)
            f = rng.uniform(0.2, 0.8)
            e1 = (0.0, 0.0, a, b, t)
            off = rng.uniform(-1, 1, 2) * (1 - f) * min(a, b) * 0.5
            e2 = (off[0], off[1], f * min(a, b), f * min(a, b) * rng.uniform(0.3, 1.0), rng.uniform(0, 2 * np.pi))
            if k % 2:
                e1, e2 = e2, e1
        elif category == "poking_out":
            e1, e2 = _poking_pair(rng)
            if k % 2:
                e1, e2 = e2, e1
        elif category == "crossing4":
            a = rng.uniform(0.5, 1.0)
            b = a / rng.uniform(3.0, 10.0)
            t1 = rng.uniform(0, 2 * np.pi)
            t2 = t1 + rng.uniform(0.3, np.pi - 0.3)
            a2 = a * rng.uniform(0.7, 1.0)
            b2 = a2 / rng.uniform(3.0, 10.0)
            off = rng.uniform(-0.3, 0.3, 2) * min(b, b2)
            e1 = (0.0, 0.0, a, b, t1)
            e2 = (off[0], off[1], a2, b2, t2)
        elif category == "far_from_origin":
            e1, e2 = _generic(rng)
            r = 10.0 ** rng.uniform(2, 5)
            phi = rng.uniform(0, 2 * np.pi)
            sx, sy = r * np.cos(phi), r * np.sin(phi)
            e1 = (e1[0] + sx, e1[1] + sy) + tuple(e1[2:])
            e2 = (e2[0] + sx, e2[1] + sy) + tuple(e2[2:])
        elif category in ("daughters_touching", "daughters_grown"):
            a_d = 10.0 ** rng.uniform(np.log10(0.25), np.log10(8.0))
            w = np.sqrt(2.0 / a_d)
            theta = rng.uniform(0, 2 * np.pi)
            c = rng.uniform(-50, 50, 2)
            n_ = np.array([np.cos(theta), np.sin(theta)])
            half = a_d * w / 4.0  # semi-axis along n of a newborn
            grow = 1.0 + (10.0 ** rng.uniform(-12, -8) if category == "daughters_grown" else 0.0)
            p1 = c + half * n_
            p2 = c - half * n_
            e1 = (p1[0], p1[1], half * grow, w / 2, theta)
            e2 = (p2[0], p2[1], half * grow, w / 2, theta)
        else:
            e1, e2 = _generic(rng)
        cases.append((particle(e1), particle(e2)))
    return cases


def _generic(rng):
    a1, b1, t1 = _random_ellipse(rng)
    a2, b2, t2 = _random_ellipse(rng)
    r = rng.uniform(0.3, 1.0) * (max(a1, b1) + max(a2, b2))
    phi = rng.uniform(0, 2 * np.pi)
    return (0.0, 0.0, a1, b1, t1), (r * np.cos(phi), r * np.sin(phi), a2, b2, t2)


def _conic(e):
    """Coefficients (a, b, c, d, e, f) of a x^2 + b xy + c y^2 + d x + e y + f = 0."""
    cx, cy, A, B, t = e
    ct, st = np.cos(t), np.sin(t)
    p = ct * ct / A**2 + st * st / B**2
    q = 2 * ct * st * (1 / A**2 - 1 / B**2)
    r = st * st / A**2 + ct * ct / B**2
    return (p, q, r, -2 * p * cx - q * cy, -2 * r * cy - q * cx, p * cx * cx + q * cx * cy + r * cy * cy - 1)


def naive_intersections(e1, e2, imag_tol=1e-8):
    """Textbook solver: eliminate y from the two conics (world coordinates), solve the
    quartic in x with ``numpy.roots``, recover y from the first conic.  Fails near
    tangency, far from the origin, for nearly identical ellipses and when two points
    share an x coordinate; kept as the baseline the robust kernel is measured against.
    """
    a1, b1, c1, d1, e1_, f1 = _conic(semi_axes(e1))
    a2, b2, c2, d2, e2_, f2 = _conic(semi_axes(e2))
    P = np.polynomial.polynomial
    # as polynomials in x: A y^2 + B(x) y + C(x)
    A1, B1, C1 = np.array([c1]), np.array([e1_, b1]), np.array([f1, d1, a1])
    A2, B2, C2 = np.array([c2]), np.array([e2_, b2]), np.array([f2, d2, a2])
    t1 = P.polysub(P.polymul(A1, C2), P.polymul(A2, C1))
    t2 = P.polysub(P.polymul(A1, B2), P.polymul(A2, B1))
    t3 = P.polysub(P.polymul(B1, C2), P.polymul(B2, C1))
    res = P.polysub(P.polymul(t1, t1), P.polymul(t2, t3))
    res = np.trim_zeros(res, "b")
    if len(res) < 2:
        return np.zeros((0, 2))
    xs = np.roots(res[::-1])
    pts = []
    for x in xs:
        if abs(x.imag) > imag_tol * max(1.0, abs(x.real)):
            continue
        x = x.real
        # y from conic 1; pick the root that best satisfies conic 2
        qa, qb, qc = c1, b1 * x + e1_, a1 * x * x + d1 * x + f1
        disc = qb * qb - 4 * qa * qc
        disc = max(disc, 0.0)
        cands = [(-qb + s * np.sqrt(disc)) / (2 * qa) for s in (1, -1)]
        y = min(cands, key=lambda y: abs(a2 * x * x + b2 * x * y + c2 * y * y + d2 * x + e2_ * y + f2))
        pts.append((x, y))
    return np.array(pts).reshape(-1, 2)
