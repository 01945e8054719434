"""Two-point orientation correlation and its damped-oscillation fit.

    c(r) = < 2 cos^2(phi_i - phi_j) - 1 >_{|x_i - x_j| in bin(r)}  ( = < cos 2(phi_i - phi_j) > )

over pairs i != j, found with the engine's cell lists (O(N) per frame up to r_max, the
minimum image across a periodic side), and the fit

    c(r) ~ a exp(-omega mu r) cos(omega r sqrt(1 - mu^2)),   omega > 0, mu in (0, 1].
"""

import numpy as np
from scipy.optimize import brentq, least_squares

from ..engine.neighbours import point_grid
from ..engine.serial import candidate_pairs

PHI_MAX = np.pi / 2 - 1e-9  # mu = cos(phi) > 0: an undamped oscillation is outside the model


def pairs_within(x, y, r_max, period_x=None):
    """All pairs (i, j), i != j counted once, closer than r_max; returns (i, j, distance)."""
    n = len(x)
    if n < 2:
        return np.zeros(0, int), np.zeros(0, int), np.zeros(0)
    if period_x and r_max > period_x / 2:
        raise ValueError(f"r_max = {r_max} exceeds half the period {period_x}: pairs would be counted twice")
    x, x0, y0, cell, nx, ny, period = point_grid(x, y, r_max, period_x)
    y = np.ascontiguousarray(y, dtype=float)
    if period and nx < 3:  # too few cells for the stencil: all pairs, minimum image
        i, j = np.triu_indices(n, 1)
        dx = x[j] - x[i]
        dx -= period * np.round(dx / period)
        d = np.hypot(dx, y[j] - y[i])
        keep = d < r_max
        return i[keep], j[keep], d[keep]
    rb = np.full(n, 0.5 * r_max)
    first, pj, pdx = candidate_pairs(n, x, y, rb, x0, y0, cell, nx, ny, period)
    pi = np.repeat(np.arange(n), np.diff(first))
    d = np.hypot(x[pj] + pdx - x[pi], y[pj] - y[pi])
    return pi, pj, d


def orientation_correlation(x, y, theta, r_edges, period_x=None):
    """Bin means of cos 2(phi_i - phi_j) over pair distances; NaN where a bin is empty.

    Returns ``(c, counts)``, one entry per bin of ``r_edges``.
    """
    r_edges = np.asarray(r_edges, dtype=float)
    i, j, d = pairs_within(x, y, r_edges[-1], period_x)
    theta = np.asarray(theta, dtype=float)
    val = np.cos(2.0 * (theta[i] - theta[j]))
    idx = np.searchsorted(r_edges, d, side="right") - 1
    ok = (idx >= 0) & (idx < len(r_edges) - 1)
    nb = len(r_edges) - 1
    counts = np.bincount(idx[ok], minlength=nb)
    sums = np.bincount(idx[ok], weights=val[ok], minlength=nb)
    with np.errstate(invalid="ignore", divide="ignore"):
        c = np.where(counts > 0, sums / np.maximum(counts, 1), np.nan)
    return c, counts


def damped_oscillation(r, a, omega, mu):
    mu = min(max(mu, 0.0), 1.0)
    return a * np.exp(-omega * mu * r) * np.cos(omega * r * np.sqrt(1.0 - mu * mu))


def fit_damped_oscillation(r, c, weights=None):
    """Least-squares fit of c(r) ~ a exp(-omega mu r) cos(omega r sqrt(1 - mu^2)).

    ``mu = cos(phi)`` with ``phi in [0, pi/2)`` is fitted, so the critically damped case
    ``mu = 1`` is an interior-smooth point rather than a singular bound.  A soft-L1 loss
    keeps noisy tails from dominating; several starts, the best kept.  Returns a dict
    with ``a, omega, mu`` and their standard errors ``a_err, omega_err`` (from the
    curvature of the cost), ``mu``'s one-standard-error interval ``mu_low, mu_high`` from
    the profile of the cost in ``phi`` (``mu_at_bound``: the interval reaches mu = 1, so
    ``mu_high`` is the bound, not a measurement) and ``mu_err``, the larger distance from
    ``mu`` to an end of that interval (one-sided at the bound), ``cost``, and
    ``resolved``: whether the decay length ``1/(omega mu)`` reaches the bin spacing (if
    not, c(r) dies within one bin and ``a`` is an extrapolation, not a measurement).
    """
    r = np.asarray(r, dtype=float)
    c = np.asarray(c, dtype=float)
    w = np.ones_like(c) if weights is None else np.asarray(weights, dtype=float)
    ok = np.isfinite(c) & np.isfinite(r) & (w > 0)
    r, c, w = r[ok], c[ok], w[ok]
    if len(r) < 4:
        raise ValueError("need at least four finite points to fit a, omega and mu")
    sw = np.sqrt(w / w.mean())

    def model(p, rr):
        a, omega, phi = p
        return a * np.exp(-omega * np.cos(phi) * rr) * np.cos(omega * rr * np.sin(phi))

    def resid(p):
        return sw * (model(p, r) - c)

    a0 = c[np.argmin(r)] if abs(c[np.argmin(r)]) > 0 else 1.0
    # decay length guess: where |c| first drops below a0/e
    below = np.nonzero(np.abs(c) < abs(a0) / np.e)[0]
    ell = r[below[0]] if len(below) else r.max()
    f_scale = 0.1 * max(np.std(c), 1e-12)
    best = None
    for phi0 in (0.0, 0.4, 0.8, 1.2):
        for scale in (0.5, 1.0, 2.0):
            p0 = [a0, 1.0 / max(scale * ell * max(np.cos(phi0), 0.3), 1e-6), phi0]
            try:
                res = least_squares(resid, p0, bounds=([-np.inf, 1e-12, 0.0], [np.inf, np.inf, PHI_MAX]),
                                    loss="soft_l1", f_scale=f_scale)
            except ValueError:
                continue
            if best is None or res.cost < best.cost:
                best = res
    a, omega, phi = best.x
    J = best.jac
    dof = max(len(r) - 3, 1)
    s2 = 2 * best.cost / dof
    try:
        cov = np.linalg.pinv(J.T @ J) * s2
        err = np.sqrt(np.maximum(np.diag(cov), 0.0))
    except np.linalg.LinAlgError:
        err = np.full(3, np.nan)
    mu = float(np.cos(phi))
    # mu's error from the profile of the cost in phi, not from the curvature: near the
    # bound mu = 1 (phi = 0) the model depends on phi only at second order, so the
    # curvature there is zero or rounding (it gave 1.5e-4 on one machine, 5.6e-4 on
    # another for the same data) while the profile is a well-posed one-sided limit.
    phi_lo, phi_hi = _profile_interval(resid, best.x, best.cost, 0.5 * s2, f_scale)
    mu_low, mu_high = float(np.cos(phi_hi)), float(np.cos(phi_lo))
    mu_err = max(mu - mu_low, mu_high - mu)
    # A decay shorter than the bin spacing is seen in one bin only: its length is an
    # upper bound and the amplitude an extrapolation (a ~ 100 at a_d = 2), not a result.
    resolved = bool(1.0 / (omega * mu) >= np.min(np.diff(np.sort(r))))
    return {"a": float(a), "omega": float(omega), "mu": mu, "a_err": float(err[0]),
            "omega_err": float(err[1]), "mu_err": float(mu_err), "mu_low": mu_low, "mu_high": mu_high,
            "mu_at_bound": bool(phi_lo == 0.0), "cost": float(best.cost), "resolved": resolved}


def _profile_interval(resid, p_best, cost_min, delta, f_scale):
    """The phi interval where the profile cost (the cost minimised over a and omega at
    fixed phi) stays within ``delta`` of its minimum: one standard error (Delta chi^2 = 1
    with the noise variance estimated from the residuals).  An end that reaches the
    parameter's range [0, PHI_MAX] is returned as that end (phi = 0: the interval
    reaches mu = 1)."""
    a, omega, phi = p_best

    def excess(p):
        res = least_squares(lambda q: resid((q[0], q[1], p)), [a, omega], bounds=([-np.inf, 1e-12], [np.inf, np.inf]),
                            loss="soft_l1", f_scale=f_scale)
        return res.cost - cost_min - delta

    if not delta > 0:
        return phi, phi
    ends = []
    for end in (0.0, PHI_MAX):
        if end == phi or excess(end) <= 0:
            ends.append(end)  # still within one standard error at the range's end
        else:
            ends.append(brentq(excess, min(end, phi), max(end, phi), xtol=1e-7))
    return ends[0], ends[1]

