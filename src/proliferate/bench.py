"""``proliferate bench``: particle-steps per second of the full step on a dense pack.

The pack is a periodic box (a periodic-sided channel segment whose open ends are far
from where anything moves during the benchmark) filled row by row with particles whose
growth progress follows a growing population's distribution (density ~ 2^-g, mean
0.443), axes along x with a little angular noise: rods in brick rows one width apart,
ellipses in hexagonal rows (packing pi / (2 sqrt 3) = 0.907).  A warm-up call compiles
and settles caches; then ``steps`` fixed steps are timed.
"""

import time

import numba
import numpy as np

from ._numba import thread_count
from .config import validate
from .engine import dynamics as D
from .engine.model import C_CONTACTS, C_STEPS, N_COUNTERS, Particles, build
from .shapes import particle_length, width_from_aspect
from .shapes import shape as shape_of


def dense_pack(shape, a_d, n, seed=0):
    """(x, y, theta, g, box_width, box_height, packing) for n particles."""
    rng = np.random.default_rng(seed)
    sh = shape_of(shape)
    W, rc = sh.sizes(a_d)
    g = -np.log2(1.0 - rng.uniform(size=n) / 2.0)
    L = particle_length(g, a_d, W)
    total_area = float(sum(sh.area_of(Li, W, rc) for Li in L))
    hexagonal = sh.hexagonal_packing
    row_h = W * (np.sqrt(3) / 2 if hexagonal else 1.0)
    # box about square, width a whole number of mean particle lengths
    box_w = np.sqrt(total_area / 0.9)
    x = np.empty(n)
    y = np.empty(n)
    row, pos, k = 0, 0.0, 0
    while k < n:
        if pos + L[k] > box_w:
            row += 1
            pos = 0.5 * L[k] if hexagonal and row % 2 else 0.0
            if pos + L[k] > box_w:
                pos = 0.0
        x[k] = pos + 0.5 * L[k] - 0.5 * box_w
        y[k] = row * row_h
        pos += L[k]
        k += 1
    box_h = (row + 1) * row_h
    y -= 0.5 * box_h - 0.5 * row_h
    theta = rng.normal(0.0, 0.02, n)
    return x, y, theta, g, box_w, box_h, total_area / (box_w * box_h)


def bench_engine(shape="rod", a_d=4.0, n=10_000, steps=50, threads=0, packing=0.92, seed=0, cfg=None):
    """Time ``steps`` steps of ``n`` packed particles; returns a dict of figures."""
    threads = thread_count(threads)
    numba.set_num_threads(threads)
    x, y, th, g, box_w, box_h, phi = dense_pack(shape, a_d, n, seed)
    # squeeze towards the requested packing fraction (rows closer together)
    if packing > phi:
        f = phi / packing
        y *= f
        box_h *= f
        phi = packing
    base = dict(cfg or {})
    base.update(shape=shape, aspect=a_d, geometry="channel", channel_width=box_w,
                channel_length=box_h + 40.0, step_control="fixed", dt_fixed=1e-6,
                max_overlap=10.0, max_chord=50.0, max_particles=10 * n)
    c = validate(base)
    model, grid = build(c)
    cap = 2 * n + 64
    arrays = [np.zeros(cap) for _ in range(5)]
    ids = np.arange(cap, dtype=np.int64)
    for a, v in zip(arrays, (x, y, th, g, np.ones(n))):
        a[:n] = v
    p = Particles(*arrays, ids)
    counters = np.zeros(N_COUNTERS, dtype=np.int64)
    dt = c["dt_fixed"]
    D.advance(n, p, n, 0.0, 2 * dt, model, grid, counters)  # compile and warm up
    contacts0 = counters[C_CONTACTS]
    steps0 = counters[C_STEPS]
    t0 = time.perf_counter()
    status, n1, *_ = D.advance(n, p, n, 2 * dt, (2 + steps) * dt, model, grid, counters)
    sec = time.perf_counter() - t0
    done = counters[C_STEPS] - steps0
    return {
        "shape": shape, "a_d": a_d, "n_particles": n, "steps": int(done), "threads": threads,
        "seconds": sec, "particle_steps_per_second": n * done / sec,
        "ns_per_particle_step": 1e9 * sec / (n * done), "packing_fraction": phi,
        "contacts_per_particle": float(counters[C_CONTACTS] - contacts0) / (done * n),
        "status": int(status),
    }


def bench_analysis(n=10_000, seed=0):
    """Seconds per call of each analysis function on one frame of n packed rods."""
    from . import analysis as A
    from .domains import domain

    x, y, th, g, box_w, box_h, _phi = dense_pack("rod", 2.0, n, seed)
    rng = np.random.default_rng(seed)
    th = th + rng.normal(0, 0.3, n)
    W = width_from_aspect(2.0)
    L = (1 + g) * 2.0 * W / 2
    vx, vy = rng.normal(size=n), rng.normal(size=n)
    s = rng.normal(size=n)
    corners = domain(dict(geometry="channel", channel_width=box_w, channel_length=box_h)).packing_boxes(15.0)
    areas = A.particle_areas(L, "rod", 2.0)
    r_edges = np.linspace(0, 12, 25)
    calls = {
        "scalar_order": lambda: A.scalar_order(th),
        "channel_order": lambda: A.channel_order(y, th, 5.0),
        "channel_centre_stress": lambda: A.channel_centre_stress(y, s, s, s, box_w, 5.0),
        "radial_flow": lambda: A.radial_flow(x, y, x + 0.01 * vx, y + 0.01 * vy, 0.2),
        "touching_pairs": lambda: A.touching_pairs(x, y, th, L, "rod", 2.0, period_x=box_w),
        "orientation_correlation": lambda: A.orientation_correlation(x, y, th, r_edges, period_x=box_w),
        "box_packing": lambda: A.box_packing(x, y, th, areas, corners, period_x=box_w),
        "local_velocity_frame": lambda: A.local_velocity_frame(x, y, vx, vy, th, k=20, period_x=box_w),
    }
    out = {}
    for name, fn in calls.items():
        fn()  # compile / warm
        t0 = time.perf_counter()
        fn()
        out[name] = time.perf_counter() - t0
    return {"n_particles": n, "seconds": out}
