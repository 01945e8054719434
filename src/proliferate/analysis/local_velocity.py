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


def _rigid_fits(x, y, vx, vy, theta, k, period_x):
    """Neighbours and the least-squares rigid motion of each particle's neighbourhood.

    Offsets are relative to particle i (minimum image across a periodic side); returns a
    dict with ``nb`` (n, k), offsets ``dx, dy`` (n, k), centroid ``cx, cy``, mean velocity
    ``ux, uy``, rotation rate ``omega``, local ``order`` and director angle ``phi``.
    """
    if len(x) <= k:
        raise ValueError(f"need more than k = {k} particles, got {len(x)}")
    nb = _neighbours(x, y, k, period_x)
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
    c2 = np.cos(2 * theta[nb]).mean(axis=1)
    s2 = np.sin(2 * theta[nb]).mean(axis=1)
    return {"nb": nb, "dx": dx, "dy": dy, "cx": cx, "cy": cy, "ux": ux, "uy": uy, "omega": omega,
            "order": np.hypot(c2, s2), "phi": 0.5 * np.arctan2(s2, c2)}


def _as_float(*arrays):
    return [np.asarray(a, dtype=float) for a in arrays]


def local_velocity_frame(x, y, vx, vy, theta, k=20, period_x=None):
    """Per particle ``(v_par, v_perp, local_order)`` relative to its k neighbours."""
    x, y, vx, vy, theta = _as_float(x, y, vx, vy, theta)
    fit = _rigid_fits(x, y, vx, vy, theta, k, period_x)
    # particle i sits at -c relative to the centroid: Omega x (-c) = (omega c_y, -omega c_x)
    relx = vx - fit["ux"] - fit["omega"] * fit["cy"]
    rely = vy - fit["uy"] + fit["omega"] * fit["cx"]
    nx, ny = np.cos(fit["phi"]), np.sin(fit["phi"])
    v_par = relx * nx + rely * ny
    v_perp = -relx * ny + rely * nx
    return v_par, v_perp, fit["order"]


def neighbourhood_sketch(x, y, vx, vy, theta, length, k=20, period_x=None):
    """The most ordered particle's neighbourhood in its co-moving, co-rotating frame,
    rotated so the local director lies along x (paper Fig. 5A/B).

    Returns a dict of arrays over the particle (first) and its k neighbours: positions
    ``x, y`` relative to the particle, ``theta`` relative to the director, ``length`` and
    relative velocities ``vx, vy``; plus ``local_order``.
    """
    x, y, vx, vy, theta, length = _as_float(x, y, vx, vy, theta, length)
    fit = _rigid_fits(x, y, vx, vy, theta, k, period_x)
    i = int(np.argmax(fit["order"]))
    members = np.concatenate([[i], fit["nb"][i]])
    px = np.concatenate([[0.0], fit["dx"][i]])
    py = np.concatenate([[0.0], fit["dy"][i]])
    # rigid motion of the neighbourhood evaluated at each member
    rvx = vx[members] - fit["ux"][i] + fit["omega"][i] * (py - fit["cy"][i])
    rvy = vy[members] - fit["uy"][i] - fit["omega"][i] * (px - fit["cx"][i])
    c, s = np.cos(fit["phi"][i]), np.sin(fit["phi"][i])
    return {"x": c * px + s * py, "y": -s * px + c * py, "vx": c * rvx + s * rvy, "vy": -s * rvx + c * rvy,
            "theta": theta[members] - fit["phi"][i], "length": length[members],
            "local_order": float(fit["order"][i])}


ORDER_EDGES = np.linspace(0.0, 1.0, 2001)


def order_binned_sums(v_par, v_perp, order, edges=ORDER_EDGES):
    """Sufficient statistics per local-order bin: ``n``, sums of ``v_par^2``, ``v_perp^2``
    and of the order. They add up over frames, runs and seeds, so tails of the pooled
    samples can be taken afterwards (:func:`binned_tail_statistics`)."""
    order = np.asarray(order, dtype=float)
    b = np.clip(np.digitize(order, edges) - 1, 0, len(edges) - 2)
    m = len(edges) - 1
    return {"n": np.bincount(b, minlength=m).astype(float),
            "v_par_sq": np.bincount(b, weights=np.asarray(v_par) ** 2, minlength=m),
            "v_perp_sq": np.bincount(b, weights=np.asarray(v_perp) ** 2, minlength=m),
            "order": np.bincount(b, weights=order, minlength=m)}


def _tail(sums, fraction, from_top):
    """Means over the ``fraction`` of samples at one end of the order axis; the boundary
    bin enters with the share needed (its samples taken as alike)."""
    n = sums["n"][::-1] if from_top else sums["n"]
    want = fraction * n.sum()
    before = np.cumsum(n) - n
    share = np.clip((want - before) / np.where(n > 0, n, 1.0), 0.0, 1.0) * (n > 0)
    if from_top:
        share = share[::-1]
    w = share * sums["n"]
    return {key: float(np.sum(share * sums[key]) / w.sum()) for key in ("v_par_sq", "v_perp_sq", "order")}, float(w.sum())


def binned_tail_statistics(sums, a_e, low=0.10, top=0.01):
    """:func:`local_velocity_statistics` from order-binned sums (exact up to the samples
    sharing the boundary bin)."""
    if sums["n"].sum() <= 0:
        raise ValueError("no local-velocity samples")
    out = {}
    for name, fraction, from_top in (("low10", low, False), ("top1", top, True)):
        m, n = _tail(sums, fraction, from_top)
        out[name] = _summary(m["v_par_sq"], m["v_perp_sq"], m["order"], a_e, n)
    return out


def _summary(p, q, order, a_e, n):
    return {"v_par_sq": p, "v_perp_sq": q, "local_order": order,
            "velocity_ratio": float(np.sqrt(p / q)) if q > 0 else np.inf,
            "viscous_flux": viscous_flux(p, q, a_e), "n": n}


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
        out[name] = _summary(p, q, float(np.mean(order[sel])), a_e, int(len(sel)))
    return out


def viscous_flux(v_par_sq, v_perp_sq, a_e):
    """min( sqrt(<v_par^2> / a_e), sqrt(<v_perp^2> a_e) )."""
    return float(min(np.sqrt(v_par_sq / a_e), np.sqrt(v_perp_sq * a_e)))
