"""Check that two workflow runs produced the same aggregates (same variables, values
equal to the bit, NaN where the other has NaN). Usage: compare_aggregates.py DIR_A DIR_B"""

import glob
import os
import sys

import xarray as xr


def main(a, b):
    names = sorted(os.path.basename(p) for p in glob.glob(os.path.join(a, "results", "aggregates", "*.nc")))
    if not names:
        sys.exit(f"no aggregates under {a}/results/aggregates")
    for name in names:
        da = xr.load_dataset(os.path.join(a, "results", "aggregates", name))
        db = xr.load_dataset(os.path.join(b, "results", "aggregates", name))
        xr.testing.assert_equal(da, db)
        print(f"{name}: identical ({len(da.data_vars)} variables)")


if __name__ == "__main__":
    main(*sys.argv[1:3])
