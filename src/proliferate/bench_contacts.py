"""Nanoseconds per pair for each contact kernel, measured inside numba on one thread.

Two pair distributions, particles of a growing population (``g`` uniform) at random
relative orientations:

* ``touching``: centre distances 0.6-1.15 of a typical reach, nearly all in contact
  (the cost of a contact);
* ``candidates``: centre distances uniform over the disk of the two bounding radii,
  which is what the cell lists hand the kernels (most are rejected early).

Ellipse rows also time the root search alone on the same pairs (without the
separating-axis shortcut) and give the ratio, measured in the same run.
"""

import json
import time

import numpy as np
from ._numba import jit

from .contacts.forces import ellipse_pair_force, rod_pair_force, solved_ellipse_pair_force
from .shapes import particle_length, width_from_aspect
from .shapes import rod as rod_shape
from .shapes import shape as shape_of


def _pairs(n, a_d, seed, shape, mix="touching"):
    rng = np.random.default_rng(seed)
    W = width_from_aspect(a_d)
    g = rng.uniform(0, 1, (2, n))
    L = particle_length(g, a_d, W)
    th = rng.uniform(0, 2 * np.pi, (2, n))
    phi = rng.uniform(0, 2 * np.pi, n)
    if mix == "touching":
        reach = 0.25 * (L[0] + L[1] + 2 * W) / 2
        d = reach * rng.uniform(0.6, 1.15, n)
    else:
        sh = shape_of(shape)
        rb = np.array([[sh.bounding_radius(Lk, a_d) for Lk in row] for row in L])
        d = (rb[0] + rb[1]) * np.sqrt(rng.uniform(0, 1, n))
    x = np.zeros((2, n))
    y = np.zeros((2, n))
    x[1] = d * np.cos(phi)
    y[1] = d * np.sin(phi)
    return W, L, th, x, y


@jit()
def _run_rods(x, y, c, s, hx, hy, rc, stiffness):
    acc = 0.0
    n = x.shape[1]
    for k in range(n):
        fx, fy, t1, t2, cx, cy, h = rod_pair_force(
            x[0, k], y[0, k], c[0, k], s[0, k], hx[0, k], hy[0, k], rc,
            x[1, k], y[1, k], c[1, k], s[1, k], hx[1, k], hy[1, k], rc, stiffness, 1.0,
        )
        acc += fx + t1
    return acc


@jit()
def _run_ellipses(x, y, c, s, a, b, stiffness, shortcut=True):
    roots = np.empty(6)
    entering = np.empty(6, dtype=np.bool_)
    acc = 0.0
    n = x.shape[1]
    touching = 0
    for k in range(n):
        args = (x[0, k], y[0, k], c[0, k], s[0, k], a[0, k], b[0, k],
                x[1, k], y[1, k], c[1, k], s[1, k], a[1, k], b[1, k], stiffness, roots, entering)
        out = ellipse_pair_force(*args) if shortcut else solved_ellipse_pair_force(*args)
        acc += out[0] + out[2]
        touching += out[7] != 0
    return acc, touching


def _time(fn, *args, repeat=5):
    fn(*args)  # compile / warm
    best = np.inf
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn(*args)
        best = min(best, time.perf_counter() - t0)
    return best


def bench_contacts(n_pairs=200_000, seed=0):
    """Return a list of result dicts, one per kernel and shape family."""
    results = []
    for mix in ("touching", "candidates"):
        results += _bench_mix(n_pairs, seed, mix)
    return results


def _bench_mix(n_pairs, seed, mix):
    results = []
    for label, a_d in (("spherocylinder", 4.0), ("rounded_rectangle", 0.75), ("rounded_rectangle", 1.5)):
        W, L, th, x, y = _pairs(n_pairs, a_d, seed, "rod", mix)
        rc = rod_shape.corner_radius(a_d, W)
        hx = np.maximum(L / 2 - rc, 0.0)
        hy = np.full_like(L, max(W / 2 - rc, 0.0))
        c, s = np.cos(th), np.sin(th)
        sec = _time(_run_rods, x, y, c, s, hx, hy, rc, 1000.0)
        results.append({"kernel": label, "a_d": a_d, "pairs": mix, "ns_per_pair": 1e9 * sec / n_pairs})
    for a_d in (0.5, 1.5, 4.0):
        W, L, th, x, y = _pairs(n_pairs, a_d, seed, "ellipse", mix)
        c, s = np.cos(th), np.sin(th)
        a = L / 2
        b = np.full_like(L, W / 2)
        sec = _time(_run_ellipses, x, y, c, s, a, b, 1.0, True)
        sec_search = _time(_run_ellipses, x, y, c, s, a, b, 1.0, False)
        _acc, touching = _run_ellipses(x, y, c, s, a, b, 1.0)
        results.append({
            "kernel": "ellipse", "a_d": a_d, "pairs": mix, "ns_per_pair": 1e9 * sec / n_pairs,
            "ns_per_pair_root_search_only": 1e9 * sec_search / n_pairs,
            "shortcut_speedup": sec_search / sec, "touching_fraction": touching / n_pairs,
        })
    return results


def main(n_pairs=200_000):
    import numba

    numba.set_num_threads(1)
    for r in bench_contacts(n_pairs):
        print(json.dumps(r))


if __name__ == "__main__":
    main()
