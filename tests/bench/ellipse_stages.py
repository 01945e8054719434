"""Where an ellipse pair kernel's time goes on a real frame, stage by stage: the
separating-axis test over all candidate pairs, then, over the pairs it leaves, the
circle-frame coefficients, the root search (``ellipse_pair_geometry``) and the whole
force (``solved_ellipse_pair_force``, the chord law's output included).  Each stage
includes the ones before it; one thread, microseconds per frame and nanoseconds per
solved pair.

Run: python tests/bench/ellipse_stages.py RUN.nc [T]   (T: the frame's time, default the last)
(session 19, on a t = 9 frame of the ellipse channel at a_d 0.5: docs/ellipse_speed.md)
"""
import sys
import time

import numba
import numpy as np

from proliferate.contacts.ellipse import (circle_frame_coefficients, ellipse_pair_geometry, separated,
                                          solve_in_first_frame)
from proliferate.contacts.forces import solved_ellipse_pair_force
from step_profile import FrameState

STAGES = ("separating axes (all candidates)", "+ coefficients", "+ root search", "whole force")


@numba.njit
def _stage(k, I, J, DX, X, Y, C, S, HX, HY, reps):
    roots = np.empty(6)
    ent = np.empty(6, dtype=np.bool_)
    acc = 0.0
    solved = 0
    for _ in range(reps):
        for q in range(I.shape[0]):
            i = I[q]
            j = J[q]
            x1, y1, c1, s1, a1, b1 = X[i], Y[i], C[i], S[i], HX[i], HY[i]
            x2, y2, c2, s2, a2, b2 = X[j] + DX[q], Y[j], C[j], S[j], HX[j], HY[j]
            if separated(x1, y1, c1, s1, a1, b1, x2, y2, c2, s2, a2, b2):
                acc += 1.0
                continue
            solved += 1
            if k == 3:  # the force kernel swaps to the smaller ellipse's frame itself
                acc += solved_ellipse_pair_force(x1, y1, c1, s1, a1, b1, x2, y2, c2, s2, a2, b2, 1.0, roots, ent)[0]
                continue
            if not solve_in_first_frame(a1, b1, a2, b2):
                x1, y1, c1, s1, a1, b1, x2, y2, c2, s2, a2, b2 = x2, y2, c2, s2, a2, b2, x1, y1, c1, s1, a1, b1
            if k == 1:
                acc += circle_frame_coefficients(x1, y1, c1, s1, a1, b1, x2, y2, c2, s2, a2, b2)[4]
            elif k == 2:
                acc += ellipse_pair_geometry(x1, y1, c1, s1, a1, b1, x2, y2, c2, s2, a2, b2, roots, ent)[2]
    return acc, solved // max(reps, 1)


def main():
    numba.set_num_threads(1)
    fs = FrameState(sys.argv[1], float(sys.argv[2]) if len(sys.argv) > 2 else None)
    I = np.repeat(np.arange(fs.n), np.diff(fs.first[:fs.n + 1]))
    J, DX = fs.pj, fs.pdx
    args = (I, J, DX, fs.p.x, fs.p.y, fs.w.c, fs.w.s, fs.w.hx, fs.w.hy)
    print(f"{sys.argv[1]}: t = {fs.t:.2f}, {fs.n} ellipses, {len(I)} candidate pairs; one thread")
    for k, name in enumerate(STAGES):
        _stage(k, *args, 1)
        reps = 200
        t0 = time.perf_counter()
        _acc, solved = _stage(k, *args, reps)
        us = (time.perf_counter() - t0) / reps * 1e6
        print(f"  {name}: {us:.0f} us per frame, {1e3 * us / solved:.0f} ns per solved pair ({solved} solved)")


if __name__ == "__main__":
    main()
