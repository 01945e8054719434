"""The 'poking_out' category: a small ellipse inside a large one whose outline crosses
the large one's over a chord of 1e-8 .. 1e-5 of the large size.

Run: python tests/report_poking_out.py [cases]
Only cases whose reference count (60 digits) is 2 and stays 2 under a one-ulp change of
any input count (float64 determines them).  For each decade of the chord it prints, as JSON
lines, the misses of ``ellipse_crossings`` (count != 2) with the small ellipse first
and with the large one first.  Before the fix (always the first ellipse's frame,
no refined dip test) the same 200 cases gave, small first / large first: 51 / 64 of 64,
2 / 30 of 55 and 0 / 0 of 60 in the decades 1e-8, 1e-7, 1e-6; after it, 4 / 4, 0 / 0 and
0 / 0 (table in docs/model.md).
"""

import json
import sys

import numpy as np

from proliferate.contacts import ellipse_crossings
from oracles.adversarial import generate_cases
from oracles.reference import as_float, poking_chord, reference_points, stable_count


def main(n=200):
    rows = {}
    for e1, e2 in generate_cases("poking_out", n, seed=101):
        ref = as_float(reference_points(e1, e2))
        if len(ref) != 2 or not stable_count(e1, e2, 2):
            continue
        decade = int(np.floor(np.log10(poking_chord(ref, e1, e2))))
        row = rows.setdefault(decade, {"chord_decade": f"1e{decade}", "cases": 0, "misses_small_first": 0,
                                       "misses_large_first": 0})
        row["cases"] += 1
        small, large = (e1, e2) if e1[3] * e1[4] <= e2[3] * e2[4] else (e2, e1)
        row["misses_small_first"] += len(ellipse_crossings(small, large)) != 2
        row["misses_large_first"] += len(ellipse_crossings(large, small)) != 2
    for decade in sorted(rows):
        print(json.dumps(rows[decade]), flush=True)


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 200)
