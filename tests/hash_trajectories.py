"""Fingerprints of a small grid of trajectories, to prove a change keeps results.

Run: python tests/hash_trajectories.py OUTDIR [--rehash] [--set KEY=VALUE ...]   (a minute
or two on 2 cores; --rehash fingerprints the files already in OUTDIR instead of
simulating; --set overrides a key in every run, e.g. an old default, to show that a
change of default is all that moved the numbers)
Simulates both shapes in every domain (periodic channel, walled channel, disk) and in
the CI config's channel and disk, then prints one line per run: the sha256 of every
variable's bytes and of the attributes that carry results (config, counters), leaving
out provenance (git commit, versions), which changes with every commit by design.
Equal lines before and after a change: the trajectories are byte-identical in all but
provenance.
"""

import hashlib
import os
import sys

import netCDF4
import numpy as np

PROVENANCE = {"git_commit", "proliferate_version", "numpy_version", "numba_version"}

GRID = {
    f"{shape}_{name}": dict(shape=shape, aspect=aspect, geometry=geometry, t_end=t_end, seed=3, **domain)
    for shape in ("rod", "ellipse")
    for name, aspect, geometry, t_end, domain in (
        ("channel", 0.75, "channel", 3.0, dict(channel_width=12.0, channel_length=12.0)),
        ("walled", 3.0, "channel", 3.0, dict(channel_width=12.0, channel_length=12.0, channel_walls=True)),
        ("disk", 4.0, "disk", 3.0, dict(disk_radius=6.0)),
        ("test_yaml_channel", 1.0, "channel", 1.5, dict(channel_width=12.0, channel_length=12.0)),
        ("test_yaml_disk", 3.0, "disk", 1.5, dict(disk_radius=6.0)),
    )
}
# the other kernel paths: Heun, both rod contact-point rules, a fixed step, noise
GRID.update({
    "rod_heun_channel": dict(GRID["rod_channel"], integrator="heun"),
    "ellipse_heun_disk": dict(GRID["ellipse_disk"], integrator="heun"),
    "rod_closest_disk": dict(GRID["rod_disk"], rod_contact_point="closest", division_angle_noise=0.05),
    "rod_load_centroid_channel": dict(GRID["rod_channel"], rod_contact_point="load_centroid"),
    "ellipse_fixed_walled": dict(GRID["ellipse_walled"], step_control="fixed", dt_fixed=2e-4),
})


def fingerprint(path):
    """``data=<variables> attrs=<result attributes> config=<config JSON>``: three
    hashes, so that a change which only adds config keys (with defaults that reproduce
    the old numbers) shows as a changed config hash and nothing else."""
    hashes = {k: hashlib.sha256() for k in ("data", "attrs", "config")}
    with netCDF4.Dataset(path) as ds:
        for name in sorted(ds.variables):
            hashes["data"].update(name.encode())
            hashes["data"].update(np.ascontiguousarray(ds[name][:].filled()).tobytes())
        for key in sorted(set(ds.ncattrs()) - PROVENANCE):
            which = "config" if key == "config" else "attrs"
            hashes[which].update(f"{key}={ds.getncattr(key)}".encode())
    return " ".join(f"{k}={h.hexdigest()[:16]}" for k, h in hashes.items())


def main(outdir, rehash=False, overrides=None):
    from proliferate.engine import simulate

    os.makedirs(outdir, exist_ok=True)
    for name, cfg in GRID.items():
        if rehash:  # fingerprints of the files already in outdir
            print(f"{name} {fingerprint(os.path.join(outdir, f'{name}.nc'))}", flush=True)
            continue
        path = os.path.join(outdir, f"{name}.nc")
        if os.path.exists(path):
            os.remove(path)
        simulate(dict(cfg, progress_interval=1e9, **(overrides or {})), path)
        print(f"{name} {fingerprint(path)}", flush=True)


if __name__ == "__main__":
    from proliferate.config import parse_set

    args = sys.argv[2:]
    sets = [args[i + 1] for i, a in enumerate(args) if a == "--set"]
    main(sys.argv[1], rehash="--rehash" in args, overrides=parse_set(sets))
