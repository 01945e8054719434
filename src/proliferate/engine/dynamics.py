"""Forces, overdamped motion, growth, division and removal: the numba core.

State is a structure of arrays (``x, y, theta, g, gamma, ids``) of capacity ``cap`` with
``n`` live particles.  One step:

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
from ..contacts.forces import ellipse_pair_force, rod_pair_force
from ..shapes import (
    ROD, bounding_radius, ellipse_area, ellipse_polar_moment, particle_length, rod_area, rod_polar_moment,
)
from .neighbours import candidate_pairs
from .rng import growth_rate, standard_normal

# float parameters
F_ASPECT, F_WIDTH, F_RC, F_STIFF, F_FRICTION, F_DXMAX, F_DTMIN, F_DTMAX, F_DTFIXED = range(9)
F_GMIN, F_GMAX, F_NOISE, F_MAXMEASURE, F_X0, F_Y0, F_CELL, F_PERIOD, F_HALFLEN, F_RADIUS, F_WALLX = range(9, 20)
N_FLOAT = 20
# int parameters
I_SHAPE, I_GEOMETRY, I_ADAPTIVE, I_HEUN, I_NX, I_NY, I_SEED, I_MAXN, I_CENTROID = range(9)
N_INT = 9
GEOM_CHANNEL = 0
GEOM_DISK = 1

# return status of advance()
OK = 0
NEED_CAPACITY = 1
ERR_NONFINITE = 2
ERR_OVERLAP = 3
ERR_STEP = 4
ERR_COUNT = 5

# counters (cumulative over a run)
C_STEPS, C_CONTACTS, C_FRAME_PENETRATIONS, C_CONTAINED, C_CROSSING4, C_WALL_CONTACTS, C_DIVISIONS, C_REMOVED = range(8)
N_COUNTERS = 8

# pair kinds
PAIR_NONE, PAIR_CONTACT, PAIR_DEEP, PAIR_CROSSING4 = 0, 1, 2, 3


@jit(parallel=True)
def particle_geometry(n, shape, a_d, width, rc, friction, g, th, L, c, s, hx, hy, rb, mut, mur):
    """Length, axis, inner frame (rods) or semi-axes (ellipses: hx=a, hy=b), mobilities."""
    for i in prange(n):
        Li = particle_length(g[i], a_d, width)
        L[i] = Li
        c[i] = np.cos(th[i])
        s[i] = np.sin(th[i])
        if shape == ROD:
            hx[i] = max(0.5 * Li - rc, 0.0)
            hy[i] = max(0.5 * width - rc, 0.0)
            A = rod_area(Li, width, rc)
            J = rod_polar_moment(Li, width, rc)
        else:
            hx[i] = 0.5 * Li
            hy[i] = 0.5 * width
            A = ellipse_area(Li, width)
            J = ellipse_polar_moment(Li, width)
        rb[i] = bounding_radius(shape, Li, width, rc)
        mut[i] = 1.0 / (friction * A)
        mur[i] = 1.0 / (friction * J)


@jit(parallel=True)
def pair_forces(n, shape, x, y, c, s, hx, hy, rc, stiffness, centroid, first, pj, pdx):
    """Force of every candidate pair into its own row: (fx, fy, tau_i, tau_j, lever_i, lever_j)."""
    npairs = first[n]
    out = np.zeros((npairs, 8))
    kind = np.zeros(npairs, dtype=np.int8)
    measure = np.zeros(npairs)
    nchunks = min(n, 256)
    for ch in prange(nchunks):
        roots = np.empty(6)
        entering = np.empty(6, dtype=np.bool_)
        lo = ch * n // nchunks
        hi = (ch + 1) * n // nchunks
        for i in range(lo, hi):
            for q in range(first[i], first[i + 1]):
                j = pj[q]
                xj = x[j] + pdx[q]
                if shape == ROD:
                    fx, fy, ti, tj, cx, cy, h = rod_pair_force(
                        x[i], y[i], c[i], s[i], hx[i], hy[i], rc,
                        xj, y[j], c[j], s[j], hx[j], hy[j], rc, stiffness, centroid,
                    )
                    if h > 0.0:
                        kind[q] = PAIR_DEEP if h > 2.0 * rc else PAIR_CONTACT
                else:
                    fx, fy, ti, tj, cx, cy, h, ek, npts = ellipse_pair_force(
                        x[i], y[i], c[i], s[i], hx[i], hy[i],
                        xj, y[j], c[j], s[j], hx[j], hy[j], stiffness, roots, entering,
                    )
                    if ek == 1:
                        kind[q] = PAIR_CROSSING4 if npts == 4 else PAIR_CONTACT
                    elif ek != 0:
                        kind[q] = PAIR_DEEP
                if kind[q] != PAIR_NONE:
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


@jit()
def wall_force(shape, xi, yi, ci, si, hx, hy, rc, stiffness, wall_x):
    """Force (fx, torque, lever_y, overlap) from the hard side walls at x = +-wall_x."""
    fx_tot = 0.0
    tau = 0.0
    sxx = 0.0
    sxy = 0.0
    meas = 0.0
    for side in (1.0, -1.0):
        if shape == ROD:
            # frame support point towards the wall; a flat side uses its midpoint
            su = 0.0 if abs(ci) <= 1e-12 else side * np.sign(ci)
            sv = 0.0 if abs(si) <= 1e-12 else -side * np.sign(si)
            px = xi + su * hx * ci - sv * hy * si
            py = yi + su * hx * si + sv * hy * ci
            d = wall_x - side * px
            h = rc - d
            if h <= 0.0:
                continue
            f = 0.5 * stiffness * np.sqrt(rc) * h * np.sqrt(h)  # flat wall: R_eff = R_c
            ly = py - yi
            lx = px + side * 0.5 * d - xi
        else:
            a = hx
            b = hy
            hsup = np.sqrt(a * a * ci * ci + b * b * si * si)
            d = wall_x - side * xi  # centre to wall along the outward normal
            if d >= hsup:
                continue
            dd = max(d, -hsup)
            chord = 2.0 * a * b * np.sqrt(hsup * hsup - dd * dd) / (hsup * hsup)
            f = stiffness * chord
            h = chord
            # chord midpoint: centre + d (R diag(a^2, b^2) R^T n) / h^2, n = (side, 0)
            ly = dd * side * (a * a - b * b) * ci * si / (hsup * hsup)
            lx = side * dd
        fx = -side * f
        fx_tot += fx
        tau += -ly * fx
        sxx += lx * fx
        sxy += 0.5 * ly * fx
        meas = max(meas, h)
    return fx_tot, tau, sxx, sxy, meas


@jit(calls_parallel=True)
def compute_forces(n, ip, fp, x, y, L, c, s, hx, hy, rb, fx, fy, tau, sxx, syy, sxy, counters, count):
    """Net force, torque and virial of every particle; returns (max measure, i, j)."""
    shape = ip[I_SHAPE]
    rc = fp[F_RC]
    stiff = fp[F_STIFF]
    first, pj, pdx = candidate_pairs(
        n, x, y, rb, fp[F_X0], fp[F_Y0], fp[F_CELL], ip[I_NX], ip[I_NY], fp[F_PERIOD]
    )
    out, kind, measure = pair_forces(n, shape, x, y, c, s, hx, hy, rc, stiff, ip[I_CENTROID] == 1, first, pj, pdx)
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
                    if shape == ROD:
                        counters[C_FRAME_PENETRATIONS] += 1
                    else:
                        counters[C_CONTAINED] += 1
                elif k == PAIR_CROSSING4:
                    counters[C_CROSSING4] += 1
            if measure[q] > worst:
                worst = measure[q]
                wi = i
                wj = j
    wall_x = fp[F_WALLX]
    if wall_x > 0.0:
        for i in range(n):
            f, t, wxx, wxy, m = wall_force(shape, x[i], y[i], c[i], s[i], hx[i], hy[i], rc, stiff, wall_x)
            if m > 0.0:
                fx[i] += f
                tau[i] += t
                sxx[i] += wxx
                sxy[i] += wxy
                if count:
                    counters[C_WALL_CONTACTS] += 1
                if m > worst:
                    worst = m
                    wi = i
                    wj = -1
    return worst, wi, wj


@jit(calls_parallel=True)
def _velocities(n, ip, fp, x, y, th, g, w, counters, count):
    """Geometry, forces and velocities at the given state; w holds the work arrays."""
    L, c, s, hx, hy, rb, mut, mur, fx, fy, tau, sxx, syy, sxy, vx, vy, om = w
    particle_geometry(n, ip[I_SHAPE], fp[F_ASPECT], fp[F_WIDTH], fp[F_RC], fp[F_FRICTION], g, th, L, c, s, hx, hy, rb, mut, mur)
    worst, wi, wj = compute_forces(n, ip, fp, x, y, L, c, s, hx, hy, rb, fx, fy, tau, sxx, syy, sxy, counters, count)
    vmax = 0.0
    imax = -1
    for i in range(n):
        vx[i] = mut[i] * fx[i]
        vy[i] = mut[i] * fy[i]
        om[i] = mur[i] * tau[i]
        v = np.sqrt(vx[i] * vx[i] + vy[i] * vy[i]) + abs(om[i]) * rb[i]
        if not (v <= vmax):  # also catches NaN
            vmax = v
            imax = i
            if v != v:
                break
    return vmax, imax, worst, wi, wj


@jit()
def work_arrays(cap):
    return (np.empty(cap), np.empty(cap), np.empty(cap), np.empty(cap), np.empty(cap),
            np.empty(cap), np.empty(cap), np.empty(cap), np.empty(cap), np.empty(cap),
            np.empty(cap), np.empty(cap), np.empty(cap), np.empty(cap), np.empty(cap),
            np.empty(cap), np.empty(cap))


@jit(calls_parallel=True)
def snapshot_virial(n, ip, fp, x, y, th, g):
    """Per-particle virial (sxx, syy, sxy) of the current state."""
    w = work_arrays(max(n, 1))
    counters = np.zeros(N_COUNTERS, dtype=np.int64)
    _velocities(n, ip, fp, x, y, th, g, w, counters, False)
    return w[11][:n].copy(), w[12][:n].copy(), w[13][:n].copy()


@jit(calls_parallel=True)
def largest_contact(n, ip, fp, x, y, th, g):
    """Largest contact measure of the state: rods the overlap depth, ellipses the chord
    (what max_overlap / max_chord bound)."""
    w = work_arrays(max(n, 1))
    counters = np.zeros(N_COUNTERS, dtype=np.int64)
    _vmax, _imax, worst, _wi, _wj = _velocities(n, ip, fp, x, y, th, g, w, counters, False)
    return worst


@jit(calls_parallel=True)
def advance(n, x, y, th, g, gam, ids, next_id, t, t_target, ip, fp, counters):
    """Step from ``t`` until ``t_target`` (reached exactly) or until something stops it.

    Returns ``(status, n, next_id, t, info_i, info_j, info_value)``; on an error the
    state is that of the start of the failing step and ``info_*`` name the particles
    (array indices) and the offending value.
    """
    cap = x.shape[0]
    geometry = ip[I_GEOMETRY]
    adaptive = ip[I_ADAPTIVE] == 1
    heun = ip[I_HEUN] == 1
    seed = ip[I_SEED]
    max_n = ip[I_MAXN]
    a_d = fp[F_ASPECT]
    width = fp[F_WIDTH]
    period = fp[F_PERIOD]
    w = work_arrays(cap)
    vx = w[14]
    vy = w[15]
    om = w[16]
    if heun:
        w2 = work_arrays(cap)
        xp = np.empty(cap)
        yp = np.empty(cap)
        thp = np.empty(cap)
        gp = np.empty(cap)
    while t < t_target:
        if 2 * n + 2 > cap:
            return NEED_CAPACITY, n, next_id, t, -1, -1, 0.0
        for i in range(n):
            if not (np.isfinite(x[i]) and np.isfinite(y[i]) and np.isfinite(th[i])):
                return ERR_NONFINITE, n, next_id, t, i, -1, np.nan
        vmax, imax, worst, wi, wj = _velocities(n, ip, fp, x, y, th, g, w, counters, True)
        if vmax != vmax or vmax == np.inf:
            return ERR_NONFINITE, n, next_id, t, imax, -1, vmax
        if worst > fp[F_MAXMEASURE]:
            return ERR_OVERLAP, n, next_id, t, wi, wj, worst
        if adaptive:
            dt = fp[F_DTMAX]
            if vmax > 0.0:
                want = fp[F_DXMAX] / vmax
                if want < fp[F_DTMIN]:
                    return ERR_STEP, n, next_id, t, imax, -1, want
                dt = min(want, dt)
        else:
            dt = fp[F_DTFIXED]
        last = t + dt >= t_target
        if last:
            dt = t_target - t
        if heun:
            while True:
                for i in range(n):
                    xp[i] = x[i] + dt * vx[i]
                    yp[i] = y[i] + dt * vy[i]
                    thp[i] = th[i] + dt * om[i]
                    gp[i] = g[i] + dt * gam[i]
                if period > 0.0:
                    for i in range(n):
                        xp[i] -= period * np.floor(xp[i] / period + 0.5)
                vmax2, imax2, _w, _i, _j = _velocities(n, ip, fp, xp, yp, thp, gp, w2, counters, False)
                if vmax2 != vmax2 or vmax2 == np.inf:
                    return ERR_NONFINITE, n, next_id, t, imax2, -1, vmax2
                # A contact that forms during the step is invisible to the start-of-step
                # velocity but dominates the corrector: reject and shrink the step until
                # the predicted velocity moves nothing more than 2 dx_max.
                if not adaptive or vmax2 * dt <= 2.0 * fp[F_DXMAX]:
                    break
                dt = fp[F_DXMAX] / vmax2
                if dt < fp[F_DTMIN]:
                    return ERR_STEP, n, next_id, t, imax2, -1, dt
                last = False
            vx2 = w2[14]
            vy2 = w2[15]
            om2 = w2[16]
            for i in range(n):
                x[i] += 0.5 * dt * (vx[i] + vx2[i])
                y[i] += 0.5 * dt * (vy[i] + vy2[i])
                th[i] += 0.5 * dt * (om[i] + om2[i])
        else:
            for i in range(n):
                x[i] += dt * vx[i]
                y[i] += dt * vy[i]
                th[i] += dt * om[i]
        for i in range(n):
            g[i] += dt * gam[i]
        t = t_target if last else t + dt
        counters[C_STEPS] += 1
        # periodic wrap into [-period/2, period/2)
        if period > 0.0:
            for i in range(n):
                x[i] -= period * np.floor(x[i] / period + 0.5)
        # removal at open boundaries (stable compaction keeps the order deterministic)
        m = 0
        for i in range(n):
            if geometry == GEOM_CHANNEL:
                keep = abs(y[i]) <= fp[F_HALFLEN]
            else:
                keep = x[i] * x[i] + y[i] * y[i] <= fp[F_RADIUS] * fp[F_RADIUS]
            if keep:
                if m != i:
                    x[m] = x[i]
                    y[m] = y[i]
                    th[m] = th[i]
                    g[m] = g[i]
                    gam[m] = gam[i]
                    ids[m] = ids[i]
                m += 1
        counters[C_REMOVED] += n - m
        n = m
        # division: daughters at r +- (L/4) n, same angle (plus optional kick), g = 0
        n_before = n
        for i in range(n_before):
            if g[i] < 1.0:
                continue
            Li = particle_length(g[i], a_d, width)
            cx = np.cos(th[i])
            sx = np.sin(th[i])
            k = n
            x[k] = x[i] - 0.25 * Li * cx
            y[k] = y[i] - 0.25 * Li * sx
            x[i] = x[i] + 0.25 * Li * cx
            y[i] = y[i] + 0.25 * Li * sx
            th[k] = th[i]
            ids[i] = next_id
            ids[k] = next_id + 1
            next_id += 2
            if fp[F_NOISE] > 0.0:
                th[k] += fp[F_NOISE] * standard_normal(seed, ids[k])
                th[i] += fp[F_NOISE] * standard_normal(seed, ids[i])
            g[i] = 0.0
            g[k] = 0.0
            gam[i] = growth_rate(seed, ids[i], fp[F_GMIN], fp[F_GMAX])
            gam[k] = growth_rate(seed, ids[k], fp[F_GMIN], fp[F_GMAX])
            n += 1
            counters[C_DIVISIONS] += 1
        if period > 0.0:
            for i in range(n):
                x[i] -= period * np.floor(x[i] / period + 0.5)
        if n > max_n:
            return ERR_COUNT, n, next_id, t, -1, -1, float(n)
    return OK, n, next_id, t, -1, -1, 0.0
