"""Cost per particle-step against N: cell lists and forces on the benchmark's dense pack."""

import numpy as np
import xarray as xr

from ..bench import bench_engine


def scaling_study(sizes=(1000, 3000, 10_000, 30_000, 100_000), shapes=("rod", "ellipse"), a_d=4.0,
                  work=2_000_000, threads=0, repeats=3):
    """Dataset over (shape, n): ``ns_per_particle_step`` (the best of ``repeats``
    timings, each of about ``work`` particle-steps: a shared machine only ever adds
    time) and ``contacts_per_particle``."""
    ns = np.full((len(shapes), len(sizes)), np.nan)
    contacts = np.full_like(ns, np.nan)
    for i, shape in enumerate(shapes):
        for j, n in enumerate(sizes):
            steps = max(5, int(work // n))
            runs = [bench_engine(shape=shape, a_d=a_d, n=int(n), steps=steps, threads=threads) for _ in range(repeats)]
            r = min(runs, key=lambda run: run["ns_per_particle_step"])
            ns[i, j] = r["ns_per_particle_step"]
            contacts[i, j] = r["contacts_per_particle"]
            threads_used = r["threads"]
    return xr.Dataset(
        {"ns_per_particle_step": (("shape", "n"), ns, {"units": "ns"}),
         "contacts_per_particle": (("shape", "n"), contacts, {"units": "1"})},
        coords={"shape": list(shapes), "n": ("n", np.asarray(sizes), {"long_name": "particles"})},
        attrs={"a_d": float(a_d), "threads": int(threads_used), "packing_fraction": 0.92, "repeats": int(repeats)},
    )
