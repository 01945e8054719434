"""Ellipse intersection solvers: failure rate per adversarial category against time per pair.

It lives with the oracles it judges by (``tests/oracles``, not the runtime package);
the workflow's ``sa_contacts`` rule imports it from here.

Solvers: the robust kernel (``ellipse_crossings``), the textbook quartic in world
coordinates (``naive_intersections``) and a cheaper fix of it, the same quartic in the
frame of the first ellipse (``naive_local_intersections``: translating and rotating first
removes the cancellation far from the origin but keeps the quartic's ill-conditioning
near tangency). Each case is judged against the 60-digit reference
(``oracles.reference``): a failure is an odd count, a wrong count (unless
a chord below 1e-7 of the size exists) or a point off by more than 16x its one-ulp spread.
"""

import time

import numpy as np
import xarray as xr

from proliferate.contacts import ellipse_crossings

from .adversarial import CATEGORIES, generate_cases, naive_intersections


def naive_local_intersections(e1, e2):
    """The naive quartic solved in the frame of ellipse 1 (centre at the origin, axes
    along x and y), its points mapped back."""
    cx, cy, t1, L1, W1 = e1
    c, s = np.cos(t1), np.sin(t1)
    dx, dy = e2[0] - cx, e2[1] - cy
    local2 = (c * dx + s * dy, -s * dx + c * dy, e2[2] - t1, e2[3], e2[4])
    pts = naive_intersections((0.0, 0.0, 0.0, L1, W1), local2)
    if len(pts) == 0:
        return pts
    return np.column_stack([cx + c * pts[:, 0] - s * pts[:, 1], cy + s * pts[:, 0] + c * pts[:, 1]])


SOLVERS = {"robust": ellipse_crossings, "naive": naive_intersections, "naive_local": naive_local_intersections}
FAILURES = ("odd", "count", "points")


def _time_per_call(solver, cases, repeat=3):
    """Best of ``repeat`` passes over the cases, seconds per call (from Python: the
    same harness for every solver; the robust kernel's in-kernel cost is in
    ``proliferate bench-contacts``)."""
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        for e1, e2 in cases:
            solver(e1, e2)
        best = min(best, (time.perf_counter() - t0) / len(cases))
    return best


def contact_study(n_cases=40, seed=11, categories=CATEGORIES):
    """Dataset over (solver, category): ``failures`` by kind, ``failure_rate``,
    ``ns_per_call``; ``cases`` per category."""
    categories = list(categories)
    from .reference import as_float, evaluate_case, reference_points  # mpmath: only here

    rng = np.random.default_rng(0)
    names = list(SOLVERS)
    fails = np.zeros((len(names), len(categories), len(FAILURES)))
    ns = np.zeros((len(names), len(categories)))
    ellipse_crossings(*generate_cases("generic", 1, seed=0)[0])  # compile outside the timing
    for c, cat in enumerate(categories):
        cases = generate_cases(cat, n_cases, seed=seed)
        refs = [as_float(reference_points(e1, e2)) for e1, e2 in cases]
        for s, name in enumerate(names):
            solver = SOLVERS[name]
            for (e1, e2), ref in zip(cases, refs):
                r = evaluate_case(e1, e2, solver, rng, reference=ref)
                kind = "odd" if not r["even"] else "count" if not r["count_ok"] else "points" if not r["points_ok"] else None
                if kind:
                    fails[s, c, FAILURES.index(kind)] += 1
            ns[s, c] = 1e9 * _time_per_call(solver, cases)
    return xr.Dataset(
        {"failures": (("solver", "category", "kind"), fails, {"long_name": "failed cases by first failure"}),
         "failure_rate": (("solver", "category"), fails.sum(axis=2) / n_cases, {"units": "1"}),
         "ns_per_call": (("solver", "category"), ns, {"units": "ns", "long_name": "time per pair, called from Python"})},
        coords={"solver": names, "category": categories, "kind": list(FAILURES)},
        attrs={"cases": int(n_cases), "seed": int(seed)},
    )
