"""Forces, overdamped motion, growth, division and removal: the numba core.

State is a structure of arrays (``Particles``: ``x, y, theta, g, gamma, ids``) of
capacity ``cap`` with ``n`` live particles; the run's parameters come as the named
records ``Model`` and ``Grid`` (``engine.model``).  One step (:func:`advance`):

1. per-particle geometry (length, frame or semi-axes, bounding radius, mobilities);
2. candidate pairs from the cell list, pair forces in parallel (each pair once, written
   to its own slot), then a serial sum into per-particle force, torque and virial --
   bit-identical for any thread count, Newton's third law exact;
3. side walls if any; velocities ``v = F / (zeta A)``, ``omega = tau / (zeta J)``;
4. the step ``dt`` (adaptive: ``dx_max / v_max`` clamped to ``[dt_min, dt_max]``, where
   ``v_max`` bounds the speed of any outline point; or fixed), shortened to land on the
   next snapshot time; explicit Euler, or Heun (predictor-corrector);
5. growth ``g += gamma dt``, periodic wrap, removal at open boundaries (stable
   compaction), division of particles with ``g >= 1``.

Per-particle virial ``s_i = sum_j (c_ij - r_i) (x) F_ij`` (symmetrised); a region's
stress is ``sum_i s_i / area``, negative under compression.
"""

import numpy as np
from numba import prange

from .._numba import jit
from ..domains.kernels import keeps, wrap_x
from ..shapes import PAIR_CROSSING4, PAIR_DEEP, PAIR_NONE, particle_length
from ..shapes import kernels as shape_kernels
from .model import (
    C_CONTACTS, C_CROSSING4, C_DIVISIONS, C_REMOVED, C_STEPS, C_WALL_CONTACTS, HEUN, N_COUNTERS, new_particles,
    new_work,
)
from .neighbours import candidate_pairs, grid_around, nearest_image_overlap
from .rng import growth_rate, standard_normal

# return status of advance()
OK = 0
NEED_CAPACITY = 1
ERR_NONFINITE = 2
ERR_OVERLAP = 3
ERR_STEP = 4
ERR_COUNT = 5


@jit(parallel=True)
def _bodies_kernel(n, shape, a_d, width, rc, friction, g, th, L, c, s, hx, hy, rb, mut, mur):
    for i in prange(n):
        Li = particle_length(g[i], a_d, width)
        L[i] = Li
        c[i] = np.cos(th[i])
        s[i] = np.sin(th[i])
        hxi, hyi, A, J, rbi = shape_kernels.body(shape, Li, width, rc)
        hx[i] = hxi
        hy[i] = hyi
        rb[i] = rbi
        mut[i] = 1.0 / (friction * A)
        mur[i] = 1.0 / (friction * J)


# The parallel kernels take plain arrays, never a record: numba 0.6x loses the writes
# of a prange loop to arrays unpacked from a named tuple of many arrays (seen here:
# eight fields unpacked at once, all writes gone).  Records stop at these wrappers.

# The pair law of one candidate pair: a call in the parallel pair kernel, which is never
# cached and so compiles in every process; inlined in its serial twin, which is cached and
# runs every workflow simulation (``twin_globals``; ``shapes.kernels.pair_inlined``).
# ``pair_law_plain`` for the shapes whose law takes no scratch arrays (the rods).
pair_law = shape_kernels.pair
pair_law_plain = shape_kernels.pair_plain

# The parallel pair kernel deals its particles out in this many chunks (each with its own
# scratch arrays), for an even load on any thread count; its serial twin takes them all as
# one chunk, so that it allocates the scratch once per evaluation, not 2 x 256 times.
PAIR_CHUNKS = 256


@jit(calls_parallel=True)
def particle_bodies(n, m, g, th, w):
    """Length, axis, the pair kernel's half-extents, bounding radius, mobilities."""
    _bodies_kernel(n, m.shape, m.a_d, m.width, m.rc, m.friction, g, th,
                     w.L, w.c, w.s, w.hx, w.hy, w.rb, w.mut, w.mur)


@jit(parallel=True, twin_globals={"pair_law": shape_kernels.pair_inlined,
                                   "pair_law_plain": shape_kernels.pair_plain_inlined, "PAIR_CHUNKS": 1})
def _pair_kernel(n, shape, rc, stiffness, smoothing, x, y, c, s, hx, hy, first, pj, pdx, listed, rb, period):
    npairs = first[n]
    out = np.zeros((npairs, 8))
    kind = np.zeros(npairs, dtype=np.int8)
    measure = np.zeros(npairs)
    scratch = shape_kernels.pair_needs_scratch(shape)
    nchunks = min(n, PAIR_CHUNKS)
    for ch in prange(nchunks):
        roots = np.empty(6 if scratch else 0)  # a chunk's own: threads never share it
        entering = np.empty(6 if scratch else 0, dtype=np.bool_)
        lo = ch * n // nchunks
        hi = (ch + 1) * n // nchunks
        for i in range(lo, hi):
            for q in range(first[i], first[i + 1]):
                j = pj[q]
                shift = pdx[q]
                if listed:
                    # the test and the image of a fresh list, on today's positions, so
                    # that exactly a fresh list's pairs are evaluated
                    near, shift = nearest_image_overlap(x[i], y[i], rb[i], x[j], y[j], rb[j], period)
                    if not near:
                        continue  # kind stays PAIR_NONE
                xj = x[j] + shift
                if scratch:
                    fx, fy, ti, tj, cx, cy, h, k = pair_law(
                        shape, x[i], y[i], c[i], s[i], hx[i], hy[i],
                        xj, y[j], c[j], s[j], hx[j], hy[j], rc, stiffness, smoothing, roots, entering,
                    )
                else:
                    fx, fy, ti, tj, cx, cy, h, k = pair_law_plain(
                        shape, x[i], y[i], c[i], s[i], hx[i], hy[i],
                        xj, y[j], c[j], s[j], hx[j], hy[j], rc, stiffness, smoothing,
                    )
                kind[q] = k
                if k != PAIR_NONE:
                    out[q, 0] = fx
                    out[q, 1] = fy
                    out[q, 2] = ti
                    out[q, 3] = tj
                    out[q, 4] = cx - x[i]
                    out[q, 5] = cy - y[i]
                    out[q, 6] = cx - xj
                    out[q, 7] = cy - y[j]
                    measure[q] = h
    return out, kind, measure


@jit(calls_parallel=True)
def pair_forces(n, m, x, y, w, first, pj, pdx, listed=False):
    """Force of every candidate pair into its own row: (fx, fy, tau_i, tau_j, lever_i,
    lever_j); its kind (``shapes.PAIR_*``) and contact measure.  ``listed``: the pairs
    come from a list made earlier with a skin (``skin_pairs``), so each is first tested
    for overlapping bounding circles and given its nearest image afresh."""
    return _pair_kernel(n, m.shape, m.rc, m.stiffness, m.smoothing, x, y, w.c, w.s, w.hx, w.hy, first, pj, pdx,
                        listed, w.rb, m.period)


@jit()
def wall_force(m, xi, yi, ci, si, hx, hy):
    """Force (fx, torque, sxx, sxy, measure) from the hard side walls at x = +-wall_x."""
    fx_tot = 0.0
    tau = 0.0
    sxx = 0.0
    sxy = 0.0
    meas = 0.0
    for side in (1.0, -1.0):
        touching, f, lx, ly, h = shape_kernels.wall_side(m.shape, side, xi, yi, ci, si, hx, hy, m.rc, m.stiffness, m.wall_x)
        if not touching:
            continue
        fx = -side * f
        fx_tot += fx
        tau += -ly * fx
        sxx += lx * fx
        sxy += 0.5 * ly * fx
        meas = max(meas, h)
    return fx_tot, tau, sxx, sxy, meas


@jit(calls_parallel=True)
def skin_pairs(n, grid, x, y, rb, skin):
    """Candidate pairs (first, pj, pdx) whose bounding circles, each widened by
    ``skin / 2``, overlap: a list that holds every touching pair as long as no particle
    has moved and grown its bounding radius by more than ``skin / 2`` in all (the
    caller's check).  ``grid``'s cells must be at least the interaction range plus
    ``skin`` wide; ``skin = 0`` is the list of one evaluation."""
    x0, y0, cell, nx, ny = grid.x0, grid.y0, grid.cell, grid.nx, grid.ny
    if grid.grows and n > 0:
        x0, y0, cell, nx, ny = grid_around(n, x, y, grid.cell)
    if skin > 0.0:
        rb = rb[:n] + 0.5 * skin
    return candidate_pairs(n, x, y, rb, x0, y0, cell, nx, ny, grid.period)


@jit(calls_parallel=True)
def compute_forces(n, m, grid, x, y, w, counters, count):
    """Net force, torque and virial of every particle into ``w``; returns (largest
    contact measure, i, j) with j = -1 for a wall."""
    first, pj, pdx = skin_pairs(n, grid, x, y, w.rb, 0.0)
    return forces_of_pairs(n, m, x, y, w, first, pj, pdx, False, counters, count)


@jit(calls_parallel=True)
def forces_of_pairs(n, m, x, y, w, first, pj, pdx, listed, counters, count):
    """:func:`compute_forces` on a given pair list (``listed`` as in ``pair_forces``):
    pair forces in parallel, then the serial sum and the walls."""
    out, kind, measure = pair_forces(n, m, x, y, w, first, pj, pdx, listed)
    fx, fy, tau, sxx, syy, sxy = w.fx, w.fy, w.tau, w.sxx, w.syy, w.sxy
    for i in range(n):
        fx[i] = 0.0
        fy[i] = 0.0
        tau[i] = 0.0
        sxx[i] = 0.0
        syy[i] = 0.0
        sxy[i] = 0.0
    worst = 0.0
    wi = -1
    wj = -1
    for i in range(n):
        for q in range(first[i], first[i + 1]):
            k = kind[q]
            if k == PAIR_NONE:
                continue
            j = pj[q]
            f0 = out[q, 0]
            f1 = out[q, 1]
            fx[i] += f0
            fy[i] += f1
            fx[j] -= f0
            fy[j] -= f1
            tau[i] += out[q, 2]
            tau[j] += out[q, 3]
            sxx[i] += out[q, 4] * f0
            syy[i] += out[q, 5] * f1
            sxy[i] += 0.5 * (out[q, 4] * f1 + out[q, 5] * f0)
            sxx[j] -= out[q, 6] * f0
            syy[j] -= out[q, 7] * f1
            sxy[j] -= 0.5 * (out[q, 6] * f1 + out[q, 7] * f0)
            if count:
                counters[C_CONTACTS] += 1
                if k == PAIR_DEEP:
                    counters[m.deep_counter] += 1
                elif k == PAIR_CROSSING4:
                    counters[C_CROSSING4] += 1
            if measure[q] > worst:
                worst = measure[q]
                wi = i
                wj = j
    if m.wall_x > 0.0:
        for i in range(n):
            f, t, wxx, wxy, h = wall_force(m, x[i], y[i], w.c[i], w.s[i], w.hx[i], w.hy[i])
            if h > 0.0:
                fx[i] += f
                tau[i] += t
                sxx[i] += wxx
                sxy[i] += wxy
                if count:
                    counters[C_WALL_CONTACTS] += 1
                if h > worst:
                    worst = h
                    wi = i
                    wj = -1
    return worst, wi, wj


@jit(calls_parallel=True)
def velocities(n, m, grid, x, y, th, g, w, counters, count):
    """Geometry, forces and velocities at the given state into ``w``; returns (speed
    bound of the fastest outline point, its particle, largest contact measure, i, j)."""
    particle_bodies(n, m, g, th, w)
    worst, wi, wj = compute_forces(n, m, grid, x, y, w, counters, count)
    vmax, imax = _rates(n, w)
    return vmax, imax, worst, wi, wj


@jit(calls_parallel=True)
def velocities_listed(n, m, x, y, w, first, pj, pdx, counters, count):
    """:func:`velocities` with the pairs taken from a skin list (``skin_pairs``) that
    the caller has checked is still valid, and with ``w`` already holding the bodies of
    this state (``particle_bodies``: the caller needs their radii for that check)."""
    worst, wi, wj = forces_of_pairs(n, m, x, y, w, first, pj, pdx, True, counters, count)
    vmax, imax = _rates(n, w)
    return vmax, imax, worst, wi, wj


@jit()
def _rates(n, w):
    """Velocities from the forces in ``w``; returns the speed bound of the fastest
    outline point and its particle."""
    vmax = 0.0
    imax = -1
    for i in range(n):
        w.vx[i] = w.mut[i] * w.fx[i]
        w.vy[i] = w.mut[i] * w.fy[i]
        w.om[i] = w.mur[i] * w.tau[i]
        v = np.sqrt(w.vx[i] * w.vx[i] + w.vy[i] * w.vy[i]) + abs(w.om[i]) * w.rb[i]
        if not (v <= vmax):  # also catches NaN
            vmax = v
            imax = i
            if v != v:
                break
    return vmax, imax


@jit(calls_parallel=True)
def snapshot_virial(n, m, grid, x, y, th, g):
    """Per-particle virial (sxx, syy, sxy) of the current state."""
    w = new_work(max(n, 1))
    counters = np.zeros(N_COUNTERS, dtype=np.int64)
    velocities(n, m, grid, x, y, th, g, w, counters, False)
    return w.sxx[:n].copy(), w.syy[:n].copy(), w.sxy[:n].copy()


@jit(calls_parallel=True)
def largest_contact(n, m, grid, x, y, th, g):
    """Largest contact measure of the state: rods the overlap depth, ellipses the chord
    (what max_overlap / max_chord bound)."""
    w = new_work(max(n, 1))
    counters = np.zeros(N_COUNTERS, dtype=np.int64)
    _vmax, _imax, worst, _wi, _wj = velocities(n, m, grid, x, y, th, g, w, counters, False)
    return worst


# -- the pieces of one step -------------------------------------------------------

@jit()
def first_nonfinite(n, p):
    """Index of the first particle with a non-finite pose, or -1."""
    for i in range(n):
        if not (np.isfinite(p.x[i]) and np.isfinite(p.y[i]) and np.isfinite(p.theta[i])):
            return i
    return -1


@jit()
def step_size(m, vmax):
    """(ok, dt): the adaptive step ``dx_max / v_max`` within [dt_min, dt_max] (not ok,
    with the wanted step, below dt_min), or the fixed step."""
    if not m.adaptive:
        return True, m.dt_fixed
    dt = m.dt_max
    if vmax > 0.0:
        want = m.dx_max / vmax
        if want < m.dt_min:
            return False, want
        dt = min(want, dt)
    return True, dt


@jit()
def wrap_all(n, x, period):
    """Positions into one period across (no-op without a period)."""
    if period > 0.0:
        for i in range(n):
            x[i] = wrap_x(x[i], period)


@jit()
def euler_move(n, p, w, dt):
    for i in range(n):
        p.x[i] += dt * w.vx[i]
        p.y[i] += dt * w.vy[i]
        p.theta[i] += dt * w.om[i]


@jit(calls_parallel=True)
def heun_move(n, p, m, grid, w, w2, pred, dt, last, counters):
    """Heun's predictor-corrector move; returns (status, dt, last, i, value).

    A contact that forms during the step is invisible to the start-of-step velocity
    but dominates the corrector: the step is rejected and shrunk until the predicted
    velocity moves nothing more than 2 dx_max.
    """
    while True:
        for i in range(n):
            pred.x[i] = p.x[i] + dt * w.vx[i]
            pred.y[i] = p.y[i] + dt * w.vy[i]
            pred.theta[i] = p.theta[i] + dt * w.om[i]
            pred.g[i] = p.g[i] + dt * p.gamma[i]
        wrap_all(n, pred.x, m.period)
        vmax2, imax2, _w, _i, _j = velocities(n, m, grid, pred.x, pred.y, pred.theta, pred.g, w2, counters, False)
        if vmax2 != vmax2 or vmax2 == np.inf:
            return ERR_NONFINITE, dt, last, imax2, vmax2
        if not m.adaptive or vmax2 * dt <= 2.0 * m.dx_max:
            break
        dt = m.dx_max / vmax2
        if dt < m.dt_min:
            return ERR_STEP, dt, last, imax2, dt
        last = False
    for i in range(n):
        p.x[i] += 0.5 * dt * (w.vx[i] + w2.vx[i])
        p.y[i] += 0.5 * dt * (w.vy[i] + w2.vy[i])
        p.theta[i] += 0.5 * dt * (w.om[i] + w2.om[i])
    return OK, dt, last, -1, 0.0


@jit()
def grow(n, p, dt):
    for i in range(n):
        p.g[i] += dt * p.gamma[i]


@jit()
def remove_outside(n, p, m, counters):
    """Drop the particles that left the domain (stable compaction keeps the order
    deterministic); returns the new count."""
    k = 0
    for i in range(n):
        if keeps(m.domain, p.x[i], p.y[i], m.removal_size):
            if k != i:
                p.x[k] = p.x[i]
                p.y[k] = p.y[i]
                p.theta[k] = p.theta[i]
                p.g[k] = p.g[i]
                p.gamma[k] = p.gamma[i]
                p.ids[k] = p.ids[i]
            k += 1
    counters[C_REMOVED] += n - k
    return k


@jit()
def divide(n, next_id, p, m, counters):
    """Divide every particle with g >= 1: daughters at r +- (L/4) n, same angle (plus the
    optional kick), g = 0, new ids and growth rates; returns (n, next_id)."""
    n_before = n
    for i in range(n_before):
        if p.g[i] < 1.0:
            continue
        Li = particle_length(p.g[i], m.a_d, m.width)
        cx = np.cos(p.theta[i])
        sx = np.sin(p.theta[i])
        k = n
        p.x[k] = p.x[i] - 0.25 * Li * cx
        p.y[k] = p.y[i] - 0.25 * Li * sx
        p.x[i] = p.x[i] + 0.25 * Li * cx
        p.y[i] = p.y[i] + 0.25 * Li * sx
        p.theta[k] = p.theta[i]
        p.ids[i] = next_id
        p.ids[k] = next_id + 1
        next_id += 2
        if m.noise > 0.0:
            p.theta[k] += m.noise * standard_normal(m.seed, p.ids[k])
            p.theta[i] += m.noise * standard_normal(m.seed, p.ids[i])
        p.g[i] = 0.0
        p.g[k] = 0.0
        p.gamma[i] = growth_rate(m.seed, p.ids[i], m.g_min, m.g_max)
        p.gamma[k] = growth_rate(m.seed, p.ids[k], m.g_min, m.g_max)
        n += 1
        counters[C_DIVISIONS] += 1
    return n, next_id


@jit(calls_parallel=True)
def advance(n, p, next_id, t, t_target, m, grid, counters):
    """Step from ``t`` until ``t_target`` (reached exactly) or until something stops it:
    checks, velocities, step size, move (Euler or Heun), growth, wrap, removal,
    division.

    Returns ``(status, n, next_id, t, info_i, info_j, info_value)``; on an error the
    state is that of the start of the failing step and ``info_*`` name the particles
    (array indices) and the offending value.
    """
    cap = p.x.shape[0]
    heun = m.integrator == HEUN
    spare = cap if heun else 1
    w = new_work(cap)
    w2 = new_work(spare)
    pred = new_particles(spare)
    while t < t_target:
        if 2 * n + 2 > cap:
            return NEED_CAPACITY, n, next_id, t, -1, -1, 0.0
        bad = first_nonfinite(n, p)
        if bad >= 0:
            return ERR_NONFINITE, n, next_id, t, bad, -1, np.nan
        vmax, imax, worst, wi, wj = velocities(n, m, grid, p.x, p.y, p.theta, p.g, w, counters, True)
        if vmax != vmax or vmax == np.inf:
            return ERR_NONFINITE, n, next_id, t, imax, -1, vmax
        if worst > m.max_measure:
            return ERR_OVERLAP, n, next_id, t, wi, wj, worst
        ok, dt = step_size(m, vmax)
        if not ok:
            return ERR_STEP, n, next_id, t, imax, -1, dt
        last = t + dt >= t_target
        if last:
            dt = t_target - t
        if heun:
            status, dt, last, i, val = heun_move(n, p, m, grid, w, w2, pred, dt, last, counters)
            if status != OK:
                return status, n, next_id, t, i, -1, val
        else:
            euler_move(n, p, w, dt)
        grow(n, p, dt)
        t = t_target if last else t + dt
        counters[C_STEPS] += 1
        wrap_all(n, p.x, m.period)
        n = remove_outside(n, p, m, counters)
        n, next_id = divide(n, next_id, p, m, counters)
        wrap_all(n, p.x, m.period)
        if n > m.max_n:
            return ERR_COUNT, n, next_id, t, -1, -1, float(n)
    return OK, n, next_id, t, -1, -1, 0.0
