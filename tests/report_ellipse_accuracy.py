"""Failure rate per adversarial category: robust kernel against the naive quartic.

Run: python tests/report_ellipse_accuracy.py [cases per category]
A case fails if the count is odd, the count is wrong (unless the true chord is below
1e-7 of the size), or a point is off by more than 16x its one-ulp input spread.
Prints one JSON line per category; the speed/accuracy study reuses this judge.
"""

import json
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
from reference_ellipse import as_float, evaluate_case, reference_points  # noqa: E402

from proliferate.contacts import ellipse_intersections  # noqa: E402
from proliferate.contacts.adversarial import CATEGORIES, generate_cases, naive_intersections  # noqa: E402


def main(n=40):
    rng = np.random.default_rng(0)
    for cat in CATEGORIES:
        cases = generate_cases(cat, n, seed=11)
        refs = [as_float(reference_points(e1, e2)) for e1, e2 in cases]
        row = {"category": cat, "cases": n}
        for name, solver in (("robust", ellipse_intersections), ("naive", naive_intersections)):
            fails = {"odd": 0, "count": 0, "points": 0}
            for (e1, e2), ref in zip(cases, refs):
                r = evaluate_case(e1, e2, solver, rng, reference=ref)
                if not r["even"]:
                    fails["odd"] += 1
                elif not r["count_ok"]:
                    fails["count"] += 1
                elif not r["points_ok"]:
                    fails["points"] += 1
            row[name] = fails
        print(json.dumps(row), flush=True)


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 40)
