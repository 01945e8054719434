"""Local velocity fluctuations in the co-moving, co-rotating frame of neighbours.

For particle i with k nearest neighbours j (itself excluded), centroid ``r_c`` and mean
velocity ``U``, the least-squares rigid motion ``v_j ~ U + Omega x (r_j - r_c)`` has

    Omega = sum_j (r_j - r_c) x (v_j - U) / sum_j |r_j - r_c|^2 .

The relative velocity ``v_rel = v_i - U - Omega x (r_i - r_c)`` is split along the
neighbours' director ``n`` and across it: ``v_par = v_rel . n``, ``v_perp = v_rel . n_perp``.
The local order is the neighbours' ``xi``.  From samples pooled over a run:

    ratio        = sqrt(<v_par^2> / <v_perp^2>)
    viscous flux = min( sqrt(<v_par^2> / a_e), sqrt(<v_perp^2> a_e) )   (paper eq. viscflux)

for the samples with the lowest 10% and the top 1% of local order.
"""

import numpy as np
from scipy.spatial import cKDTree


def _neighbours(x, y, k, period_x):
    pts = np.column_stack([x, y])
    if period_x:
        pts[:, 0] = np.mod(pts[:, 0], period_x)
        span = np.ptp(pts[:, 1]) + 1.0
        pts[:, 1] -= pts[:, 1].min()
        tree = cKDTree(pts, boxsize=[period_x, 10 * span + 1.0])
    else:
        tree = cKDTree(pts)
    _d, idx = tree.query(pts, k=k + 1)
    return idx[:, 1:]  # drop the particle itself (distance 0, first)


def local_velocity_frame(x, y, vx, vy, theta, k=20, period_x=None):
    """Per particle ``(v_par, v_perp, local_order)`` relative to its k neighbours."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    vx = np.asarray(vx, dtype=float)
    vy = np.asarray(vy, dtype=float)
    theta = np.asarray(theta, dtype=float)
    if len(x) <= k:
        raise ValueError(f"need more than k = {k} particles, got {len(x)}")
    nb = _neighbours(x, y, k, period_x)
    # neighbour offsets relative to particle i (minimum image), then to their centroid
    dx = x[nb] - x[:, None]
    if period_x:
        dx -= period_x * np.round(dx / period_x)
    dy = y[nb] - y[:, None]
    cx = dx.mean(axis=1)
    cy = dy.mean(axis=1)
    ox = dx - cx[:, None]
    oy = dy - cy[:, None]
    ux = vx[nb].mean(axis=1)
    uy = vy[nb].mean(axis=1)
    wx = vx[nb] - ux[:, None]
    wy = vy[nb] - uy[:, None]
    omega = (ox * wy - oy * wx).sum(axis=1) / (ox * ox + oy * oy).sum(axis=1)
    # particle i sits at -c relative to the centroid
    relx = vx - ux - omega * (cy)  # Omega x (-c) = (omega c_y, -omega c_x)
    rely = vy - uy + omega * (cx)
    c2 = np.cos(2 * theta[nb]).mean(axis=1)
    s2 = np.sin(2 * theta[nb]).mean(axis=1)
    order = np.hypot(c2, s2)
    phi = 0.5 * np.arctan2(s2, c2)
    nx, ny = np.cos(phi), np.sin(phi)
    v_par = relx * nx + rely * ny
    v_perp = -relx * ny + rely * nx
    return v_par, v_perp, order


def local_velocity_statistics(v_par, v_perp, order, a_e, low=0.10, top=0.01):
    """Statistics of the lowest ``low`` and the top ``top`` fractions in local order.

    Returns a dict of dicts ``{"low10": {...}, "top1": {...}}`` with ``v_par_sq``,
    ``v_perp_sq``, ``local_order``, ``velocity_ratio``, ``viscous_flux`` and ``n``.
    """
    order = np.asarray(order)
    sorted_idx = np.argsort(order, kind="stable")
    n = len(order)
    out = {}
    for name, sel in (("low10", sorted_idx[: max(1, int(round(low * n)))]),
                      ("top1", sorted_idx[n - max(1, int(round(top * n))):])):
        p = float(np.mean(np.asarray(v_par)[sel] ** 2))
        q = float(np.mean(np.asarray(v_perp)[sel] ** 2))
        out[name] = {"v_par_sq": p, "v_perp_sq": q, "local_order": float(np.mean(order[sel])),
                     "velocity_ratio": float(np.sqrt(p / q)) if q > 0 else np.inf,
                     "viscous_flux": viscous_flux(p, q, a_e), "n": int(len(sel))}
    return out


def viscous_flux(v_par_sq, v_perp_sq, a_e):
    """min( sqrt(<v_par^2> / a_e), sqrt(<v_perp^2> a_e) )."""
    return float(min(np.sqrt(v_par_sq / a_e), np.sqrt(v_perp_sq * a_e)))
