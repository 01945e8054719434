"""Where an explicit step's time goes, on a frame of a finished run: the particle bodies,
the cell list, the pair kernel and the whole velocity evaluation, each timed from Python
on one thread (microseconds per call), for the parallel kernels and for their serial
twins (``engine.serial``: what every workflow simulation runs), side by side in one run;
for ellipses also how many candidate pairs a separating axis rules out, how many the root
search finds disjoint, how many touch.

Run: python tests/bench/step_profile.py RUN.nc [T]   (T: the frame's time, default the last)
(session 17, on session 16's ellipse_channel_ad0.5_seed0.nc at t = 12: the pair kernel is
1.6 of 1.8 ms; docs/default_run_cost.md.  Session 27: the twins' cell list had been 2.5x
the parallel kernel's, from the atomic reference counting of arrays passed to a call per
particle; docs/ellipse_speed.md)
"""
import sys
import time

import numba
import numpy as np

from proliferate.config import validate
from proliferate.contacts.ellipse import separated
from proliferate._numba import serial_twin
from proliferate.engine import dynamics as D
from proliferate.engine import serial as S
from proliferate.engine.model import N_COUNTERS, Particles, build, new_work
from proliferate.io import read_trajectory


def per_call_us(fn, reps=100, rounds=9):
    """The quickest of ``rounds`` batches of ``reps`` calls (microseconds per call): the
    least disturbed figure on a shared machine."""
    fn()
    best = np.inf
    for _ in range(rounds):
        t0 = time.perf_counter()
        for _ in range(reps):
            fn()
        best = min(best, (time.perf_counter() - t0) / reps * 1e6)
    return best


class FrameState:
    """One frame of a run as the engine's state: the model and grid, particles ``p`` (the
    file's float32 pose: a state like the run's, not its own), bodies ``w`` and the cell
    list's candidate pairs (``first``, ``pj``, ``pdx``)."""

    def __init__(self, path, t_at=None):
        tr = read_trajectory(path)
        k = len(tr) - 1 if t_at is None else int(np.argmin(abs(tr.time - t_at)))
        f = tr.frames[k]
        self.t = tr.time[k]
        self.n = n = len(f["x"])
        self.cfg = validate(tr.config)
        self.model, self.grid = build(self.cfg)
        cap = 4 * n + 64
        arr = {}
        for name in ("x", "y", "theta", "g", "growth_rate"):
            a = np.zeros(cap)
            a[:n] = f[name].astype(np.float64)
            arr[name] = a
        ids = np.zeros(cap, dtype=np.int64)
        ids[:n] = f["id"]
        self.p = Particles(arr["x"], arr["y"], arr["theta"], arr["g"], arr["growth_rate"], ids)
        self.w = new_work(cap)
        D.particle_bodies(n, self.model, self.p.g, self.p.theta, self.w)
        self.first, self.pj, self.pdx = D.skin_pairs(n, self.grid, self.p.x, self.p.y, self.w.rb, 0.0)

    def pair_forces(self):
        return D.pair_forces(self.n, self.model, self.p.x, self.p.y, self.w, self.first, self.pj, self.pdx, False)


def main(path, t_at=None):
    numba.set_num_threads(1)
    fs = FrameState(path, t_at)
    n, model, grid, cfg, p, w, first, pj, pdx = fs.n, fs.model, fs.grid, fs.cfg, fs.p, fs.w, fs.first, fs.pj, fs.pdx
    counters = np.zeros(N_COUNTERS, dtype=np.int64)
    twin_velocities, twin_skin_pairs = serial_twin(D.velocities), serial_twin(D.skin_pairs)
    kernels = {  # (parallel kernel, serial twin)
        "bodies": (lambda: D.particle_bodies(n, model, p.g, p.theta, w),
                   lambda: S.particle_bodies(n, model, p.g, p.theta, w)),
        "cell list": (lambda: D.skin_pairs(n, grid, p.x, p.y, w.rb, 0.0),
                      lambda: twin_skin_pairs(n, grid, p.x, p.y, w.rb, 0.0)),
        "pair kernel": (fs.pair_forces,
                        lambda: S.pair_forces(n, model, p.x, p.y, w, first, pj, pdx, False)),
        "velocities (all of it)": (
            lambda: D.velocities(n, model, grid, p.x, p.y, p.theta, p.g, w, counters, True),
            lambda: twin_velocities(n, model, grid, p.x, p.y, p.theta, p.g, w, counters, True)),
    }
    print(f"{path}: t = {fs.t:.2f}, {n} particles, {first[n]} candidate pairs; microseconds per call, one thread")
    print("  kernel: parallel kernel / serial twin (the workflow's) / their ratio (> 1: the twin is quicker)")
    for name, (par, twin) in kernels.items():
        a, b = per_call_us(par), per_call_us(twin)
        print(f"  {name}: {a:.1f} / {b:.1f} / {a / b:.2f}")
    if cfg["shape"] == "ellipse":
        _out, kind, _m = fs.pair_forces()
        n_sep = n_disjoint = n_touch = 0
        for i in range(n):
            for q in range(first[i], first[i + 1]):
                j = pj[q]
                if separated(p.x[i], p.y[i], w.c[i], w.s[i], w.hx[i], w.hy[i],
                             p.x[j] + pdx[q], p.y[j], w.c[j], w.s[j], w.hx[j], w.hy[j]):
                    n_sep += 1
                elif kind[q] == 0:
                    n_disjoint += 1
                else:
                    n_touch += 1
        print(f"  pairs: {n_sep} ruled out by a separating axis, {n_disjoint} found disjoint by the root search, "
              f"{n_touch} touching")


if __name__ == "__main__":
    main(sys.argv[1], float(sys.argv[2]) if len(sys.argv) > 2 else None)
