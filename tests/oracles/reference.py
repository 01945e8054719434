"""High-precision reference for ellipse intersections (mpmath, 60 digits).

Two independent formulations: the outline of ellipse 1 parametrised as a unit circle and
the other conic evaluated on it (roots of a complex quartic in z = exp(i t)), and the
same with the roles swapped.  The tests require them to agree before trusting either.
"""

import mpmath as mp
import numpy as np

DPS = 60


def _points_on_first(e1, e2):
    x1, y1, t1, L1, W1 = (mp.mpf(v) for v in e1)
    x2, y2, t2, L2, W2 = (mp.mpf(v) for v in e2)
    a1, b1, a2, b2 = L1 / 2, W1 / 2, L2 / 2, W2 / 2  # particles (x, y, theta, length, width)
    c1, s1 = mp.cos(t1), mp.sin(t1)
    phi = t2 - t1
    ux, uy = mp.cos(phi), mp.sin(phi)
    wx, wy = x2 - x1, y2 - y1
    dxr = c1 * wx + s1 * wy
    dyr = -s1 * wx + c1 * wy
    ia, ib = 1 / a2**2, 1 / b2**2
    m11 = a1 * a1 * (ux * ux * ia + uy * uy * ib)
    m12 = a1 * b1 * ux * uy * (ia - ib)
    m22 = b1 * b1 * (uy * uy * ia + ux * ux * ib)
    qx, qy = dxr / a1, dyr / b1
    A = (m11 - m22) / 2
    B = m12
    C = -2 * (m11 * qx + m12 * qy)
    D = -2 * (m12 * qx + m22 * qy)
    E = (m11 + m22) / 2 + m11 * qx * qx + 2 * m12 * qx * qy + m22 * qy * qy - 1
    coeffs = [(A - 1j * B) / 2, (C - 1j * D) / 2, E, (C + 1j * D) / 2, (A + 1j * B) / 2]
    coeffs = [mp.mpc(c) for c in coeffs]
    # exact circles: f has degree one in cos/sin, z^2 f loses its outer coefficients
    while len(coeffs) > 1 and coeffs[0] == 0 and coeffs[-1] == 0:
        coeffs = coeffs[1:-1]
    if len(coeffs) == 1:
        return []
    roots = mp.polyroots(coeffs[::-1], maxsteps=400, extraprec=4 * DPS, asc=True)
    pts = []
    for z in roots:
        if abs(abs(z) - 1) < mp.mpf(10) ** (-DPS // 2 + 5):
            t = mp.arg(z)
            ex, ey = a1 * mp.cos(t), b1 * mp.sin(t)
            pts.append((x1 + c1 * ex - s1 * ey, y1 + s1 * ex + c1 * ey))
    return pts


def reference_points(e1, e2):
    """Intersection points as a list of mpf pairs, checked by the swapped formulation."""
    with mp.workdps(DPS):
        p = _points_on_first(e1, e2)
        q = _points_on_first(e2, e1)
        if len(p) != len(q):
            raise AssertionError(f"reference formulations disagree on the count: {len(p)} vs {len(q)}")
        for a in p:
            d = min(mp.sqrt((a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2) for b in q)
            if d > mp.mpf(10) ** (-DPS // 3):
                raise AssertionError(f"reference formulations disagree by {d}")
        return p


def as_float(points):
    return np.array([[float(x), float(y)] for x, y in points]).reshape(-1, 2)


def ulp_neighbours(e1, e2):
    """Every input pair with one of the ten numbers moved by one ulp up or down."""
    base = list(e1) + list(e2)
    for k, v in enumerate(base):
        if v == 0.0:
            continue  # the ulp of an exact zero says nothing about the problem's scale
        for direction in (np.inf, -np.inf):
            p = list(base)
            p[k] = float(np.nextafter(v, direction))
            yield tuple(p[:5]), tuple(p[5:])


def ulp_spread(e1, e2, ref):
    """Largest move of the true points when one input moves by one ulp (inf if the count
    changes: the problem is then not posed to float64 precision)."""
    spread = 0.0
    with mp.workdps(DPS):
        for p1, p2 in ulp_neighbours(e1, e2):
            pref = as_float(_points_on_first(p1, p2))
            if len(pref) != len(ref):
                return np.inf
            spread = max(spread, _match_error(pref, ref))
    return spread


def stable_count(e1, e2, count):
    """Whether the reference count is ``count`` for every one-ulp neighbour of the input
    (the count is then determined by the float64 numbers themselves)."""
    with mp.workdps(DPS):
        return all(len(_points_on_first(p1, p2)) == count for p1, p2 in ulp_neighbours(e1, e2))


def size_of(e1, e2):
    """The larger semi-axis of a pair of particles (x, y, theta, length, width)."""
    return 0.5 * max(e1[3], e1[4], e2[3], e2[4])


def poking_chord(points, e1, e2):
    """Chord of a two-point pair relative to the larger ellipse's size."""
    return float(np.hypot(*(points[1] - points[0]))) / size_of(e1, e2)


def _match_error(ours, ref):
    """Largest distance from a reference point to its nearest computed point."""
    if len(ref) == 0:
        return 0.0
    return max(float(np.min(np.hypot(*(ours - r).T))) for r in ref)


def _shortest_chord(points):
    out = np.inf
    for i in range(len(points)):
        for j in range(i + 1, len(points)):
            out = min(out, float(np.hypot(*(points[i] - points[j]))))
    return out


def evaluate_case(e1, e2, solver, rng=None, reference=None):
    """Judge ``solver(e1, e2) -> (k, 2) points`` on one pair against the reference.

    Returns a dict: ``even``; ``exempt`` (a chord below 1e-7 of the size, true or
    returned: near-tangency, where the issue allows either count); ``count_ok``;
    ``error`` (largest point error), ``spread`` (largest move of the true points under a
    one-ulp change of any single input) and ``tol = 16 spread + 16 eps (size + position)``;
    ``points_ok``.
    """
    ref = as_float(reference_points(e1, e2)) if reference is None else reference
    size = size_of(e1, e2)
    pos = max(abs(e1[0]), abs(e1[1]), abs(e2[0]), abs(e2[1]))
    ours = np.asarray(solver(e1, e2), dtype=float).reshape(-1, 2)
    exempt = min(_shortest_chord(ref), _shortest_chord(ours)) < 1e-7 * size
    out = {"n_ref": len(ref), "n": len(ours), "even": len(ours) % 2 == 0, "exempt": exempt}
    out["count_ok"] = exempt or len(ours) == len(ref)
    out["error"], out["tol"], out["spread"] = 0.0, np.inf, 0.0
    if len(ours) == len(ref) and len(ref) > 0 and not exempt:
        spread = ulp_spread(e1, e2, ref)
        out["error"] = _match_error(ours, ref)
        out["tol"] = 16 * spread + 16 * np.finfo(float).eps * (size + pos)
        out["spread"] = spread
    out["points_ok"] = out["error"] <= out["tol"]
    return out
