"""How much work the ellipse root search does on a real frame: residual evaluations per
root solve (by what it solves) and the pair kernel's time, one thread.

Run: PYTHONPATH=SRC python tests/bench/root_polish.py RUN.nc [T] [--label NAME]
(SRC: a checkout's src/ folder, e.g. a `git worktree` of an older commit, so that two
revisions are measured by the same script; T: the frame's time, default the last.)
Prints one markdown row: label, touching pairs, evaluations per solve for the roots
(f = 0), extrema (f' = 0) and short-chord offsets, and microseconds per pair-kernel call.

The counts come from replaying ``circle_frame_roots`` and ``chord_midangle`` in Python
(their ``py_func``) with the module's ``_newton`` swapped for its Python body and its
residual wrapped by a counter; the kernels themselves are not changed.  The timing is
the compiled kernel's, as `step_profile.py` measures it.
"""

import argparse
import time

import numba
import numpy as np

from proliferate.config import validate
from proliferate.contacts import ellipse as E
from proliferate.engine import dynamics as D
from proliferate.engine.model import Particles, build, new_work
from proliferate.io import read_trajectory

MODES = {0: "root", 1: "extremum", 2: "offset"}


def frame_pairs(path, t_at):
    """Candidate pairs of one frame as the engine hands them to the kernel, and the
    state to time the kernel on."""
    tr = read_trajectory(path)
    k = len(tr) - 1 if t_at is None else int(np.argmin(abs(tr.time - t_at)))
    f = tr.frames[k]
    n = len(f["x"])
    model, grid = build(validate(tr.config))
    cap = 4 * n + 64
    arr = {}
    for name in ("x", "y", "theta", "g", "growth_rate"):
        a = np.zeros(cap)
        a[:n] = f[name].astype(np.float64)
        arr[name] = a
    ids = np.zeros(cap, dtype=np.int64)
    ids[:n] = f["id"]
    p = Particles(arr["x"], arr["y"], arr["theta"], arr["g"], arr["growth_rate"], ids)
    w = new_work(cap)
    D.particle_bodies(n, model, p.g, p.theta, w)
    first, pj, pdx = D.skin_pairs(n, grid, p.x, p.y, w.rb, 0.0)
    rows = []
    for i in range(n):
        for q in range(first[i], first[i + 1]):
            j = pj[q]
            rows.append((p.x[i], p.y[i], w.c[i], w.s[i], w.hx[i], w.hy[i],
                         p.x[j] + pdx[q], p.y[j], w.c[j], w.s[j], w.hx[j], w.hy[j]))
    return rows, (n, model, p, w, first, pj, pdx), tr.time[k]


def count_evaluations(rows):
    """Touching pairs, and per mode (solves, residual evaluations), over the pairs that
    no separating axis rules out, each solved in the smaller ellipse's frame as the
    force kernel does."""
    counts = {m: [0, 0] for m in MODES}
    residual = E._residual.py_func
    newton = E._newton.py_func

    def counting_residual(mode, *args):
        counts[mode][1] += 1
        return residual(mode, *args)

    def counting_newton(mode, *args, **kw):
        counts[mode][0] += 1
        return newton(mode, *args, **kw)

    saved = E._residual, E._newton
    E._residual, E._newton = counting_residual, counting_newton
    touching = 0
    try:
        roots = np.empty(6)
        entering = np.empty(6, dtype=np.bool_)
        for r in rows:
            if E.separated(*r):
                continue
            if not E.solve_in_first_frame(r[4], r[5], r[10], r[11]):
                r = r[6:] + r[:6]
            A, B, C, Dd, Ee, err, _qx, _qy = E.circle_frame_coefficients(*r)
            n, _all_neg = E.circle_frame_roots.py_func(A, B, C, Dd, Ee, err, roots, entering, tuple(r))
            if n == 0:
                continue
            touching += 1
            first = 0 if entering[0] else 1
            for j in range(first, n, 2):
                tb = roots[j + 1] if j + 1 < n else roots[0]
                E.chord_midangle.py_func(roots[j], tb, A, B, C, Dd, Ee)
    finally:
        E._residual, E._newton = saved
    return touching, counts


def kernel_us(state, reps=200):
    n, model, p, w, first, pj, pdx = state
    run = lambda: D.pair_forces(n, model, p.x, p.y, w, first, pj, pdx, False)
    run()
    t0 = time.perf_counter()
    for _ in range(reps):
        run()
    return (time.perf_counter() - t0) / reps * 1e6


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run")
    ap.add_argument("t", nargs="?", type=float, default=None)
    ap.add_argument("--label", default="this tree")
    args = ap.parse_args()
    numba.set_num_threads(1)
    rows, state, t = frame_pairs(args.run, args.t)
    touching, counts = count_evaluations(rows)
    per = {m: (c[1] / c[0] if c[0] else float("nan")) for m, c in counts.items()}
    us = kernel_us(state)
    print(f"| {args.label} | t = {t:.1f}: {len(rows)} candidate pairs, {touching} touching | "
          + " | ".join(f"{per[m]:.2f} ({counts[m][0]})" for m in MODES) + f" | {us:.0f} |")


if __name__ == "__main__":
    main()
