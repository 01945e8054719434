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

from proliferate.contacts import ellipse as E
from step_profile import FrameState

MODES = {0: "root", 1: "extremum", 2: "offset"}


def candidate_rows(fs):
    """The candidate pairs of a ``FrameState`` as the kernel's argument tuples."""
    p, w = fs.p, fs.w
    rows = []
    for i in range(fs.n):
        for q in range(fs.first[i], fs.first[i + 1]):
            j = fs.pj[q]
            rows.append((p.x[i], p.y[i], w.c[i], w.s[i], w.hx[i], w.hy[i],
                         p.x[j] + fs.pdx[q], p.y[j], w.c[j], w.s[j], w.hx[j], w.hy[j]))
    return rows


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


def kernel_us(fs, reps=200):
    fs.pair_forces()
    t0 = time.perf_counter()
    for _ in range(reps):
        fs.pair_forces()
    return (time.perf_counter() - t0) / reps * 1e6


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run")
    ap.add_argument("t", nargs="?", type=float, default=None)
    ap.add_argument("--label", default="this tree")
    args = ap.parse_args()
    numba.set_num_threads(1)
    fs = FrameState(args.run, args.t)
    rows = candidate_rows(fs)
    touching, counts = count_evaluations(rows)
    per = {m: (c[1] / c[0] if c[0] else float("nan")) for m, c in counts.items()}
    us = kernel_us(fs)
    print(f"| {args.label} | t = {fs.t:.1f}: {len(rows)} candidate pairs, {touching} touching | "
          + " | ".join(f"{per[m]:.2f} ({counts[m][0]})" for m in MODES) + f" | {us:.0f} |")


if __name__ == "__main__":
    main()
