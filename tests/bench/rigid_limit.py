"""The rigid limit (issue 11, item 2): the default channel (20 x 30, t_end = 14,
statistics over t >= 10, central band 3) run at the default stiffness times each factor,
per shape and a_d, with the channel and overlap studies of the workflow.  Prints and
writes, per run: Q_yy, the stress anisotropy sigma_xx/sigma_yy, the packing fraction of
the central band, the median and largest overlap, the explicit steps and the wall time.

Run: python tests/bench/rigid_limit.py OUT.json [shape:a_d ...] [--factors 1,4,16,64]
(default rod:0.5 rod:4; rods take 1-10 min per run on one core, ellipses far longer:
explicit cost grows like stiffness^0.5 for rods and ^0.8 for ellipses).
"""

import json
import sys
import time

import numpy as np

from proliferate import analysis as A
from proliferate.config import validate
from proliferate.engine.simulation import Run
from proliferate.io import read_trajectory
from proliferate.shapes import shape as shape_of
from proliferate.studies import channel, overlap

T_END, T_MIN, BAND = 14.0, 10.0, 3.0


def central_packing(traj, t_min, band):
    """Particle area over band area in |y| < band, mean over the steady frames."""
    cfg = traj.config
    out = []
    for t, f in zip(traj.time, traj.frames):
        if t < t_min - 1e-9:
            continue
        inside = np.abs(f["y"]) < band
        areas = A.particle_areas(f["length"], cfg["shape"], cfg["aspect"])
        out.append(areas[inside].sum() / (cfg["channel_width"] * 2 * band))
    return float(np.mean(out))


def one(shape, a_d, factor, path):
    key = shape_of(shape).stiffness_key
    base = validate(dict(shape=shape, aspect=a_d))[key]
    cfg = dict(shape=shape, aspect=a_d, geometry="channel", t_end=T_END, seed=0, threads=1, **{key: base * factor})
    t0 = time.perf_counter()
    Run(cfg, path).run()
    wall = time.perf_counter() - t0
    traj = read_trajectory(path, require_complete=True)
    ch = channel.study(traj, T_MIN, BAND)
    ov = overlap.study(traj, T_MIN, BAND)
    return {"shape": shape, "a_d": a_d, "factor": factor, "stiffness": base * factor, "wall_s": wall,
            "steps": int(traj.attrs["n_steps"]), "Q_yy": float(ch["Q_yy_mean"]),
            "stress_anisotropy": float(ch["sigma_xx_mean"] / ch["sigma_yy_mean"]),
            "packing_fraction": central_packing(traj, T_MIN, BAND),
            "overlap_median": float(ov["overlap_median"]), "overlap_max": float(ov["overlap_max"]),
            "n_deep": int(ov["n_deep"])}


def main(argv):
    out = argv[0]
    factors = [1.0, 4.0, 16.0, 64.0]
    cases = []
    for arg in argv[1:]:
        if arg.startswith("--factors"):
            continue
        if ":" in arg:
            s, a = arg.split(":")
            cases.append((s, float(a)))
    if "--factors" in argv:
        factors = [float(f) for f in argv[argv.index("--factors") + 1].split(",")]
    cases = cases or [("rod", 0.5), ("rod", 4.0)]
    rows = []
    for shape, a_d in cases:
        for factor in factors:
            row = one(shape, a_d, factor, f"{out}.{shape}{a_d:g}x{factor:g}.nc")
            rows.append(row)
            print(json.dumps(row), flush=True)
            with open(out, "w") as fh:
                json.dump(rows, fh, indent=1)


if __name__ == "__main__":
    main(sys.argv[1:])
