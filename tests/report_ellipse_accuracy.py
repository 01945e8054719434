"""Failure rate per adversarial category: robust kernel against the naive quartic.

Run: python tests/report_ellipse_accuracy.py [cases per category]
A case fails if the count is odd, the count is wrong (unless the true chord is below
1e-7 of the size), or a point is off by more than 16x its one-ulp input spread. Prints
one JSON line per category; the same study, as netCDF and a chart, is part of
``snakemake speed_accuracy`` (proliferate.speed_accuracy.contacts).
"""

import json
import sys

from oracles.solver_study import contact_study


def main(n=40):
    ds = contact_study(n_cases=n)
    for cat in ds["category"].values:
        row = {"category": str(cat), "cases": n}
        for solver in ds["solver"].values:
            f = ds["failures"].sel(solver=solver, category=cat)
            row[str(solver)] = {str(k): int(f.sel(kind=k)) for k in ds["kind"].values}
            row[f"{solver}_ns_per_call"] = round(float(ds["ns_per_call"].sel(solver=solver, category=cat)))
        print(json.dumps(row), flush=True)


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 40)
