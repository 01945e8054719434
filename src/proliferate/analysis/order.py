"""Nematic order (paper: Q_ij = <2 n_i n_j - delta_ij>, xi = sqrt(-det Q)).

With ``n = (cos theta, sin theta)``: ``Q_xx = <cos 2theta> = -Q_yy``,
``Q_xy = <sin 2theta>``, so ``xi = sqrt(Q_xx^2 + Q_xy^2)`` in [0, 1].
"""

import numpy as np


def nematic_tensor(theta, weights=None):
    """2x2 nematic tensor Q = <2 n n - I> (optionally weighted)."""
    theta = np.asarray(theta, dtype=float)
    if theta.size == 0:
        return np.full((2, 2), np.nan)
    c = np.average(np.cos(2 * theta), weights=weights)
    s = np.average(np.sin(2 * theta), weights=weights)
    return np.array([[c, s], [s, -c]])


def scalar_order(theta, weights=None):
    """xi = sqrt(-det Q): 1 for perfect alignment, ~1/sqrt(N) for random angles."""
    q = nematic_tensor(theta, weights)
    return float(np.sqrt(max(-np.linalg.det(q), 0.0))) if np.isfinite(q).all() else np.nan


def director(theta, weights=None):
    """Unit director: principal eigenvector of Q (angle (1/2) atan2(Q_xy, Q_xx))."""
    q = nematic_tensor(theta, weights)
    phi = 0.5 * np.arctan2(q[0, 1], q[0, 0])
    return np.array([np.cos(phi), np.sin(phi)])


def channel_order(y, theta, band):
    """Q_yy = <2 sin^2 theta - 1> over particles with |y| < band: +1 is full alignment
    along the channel (growth axes pointing to the outlets), -1 across it."""
    y = np.asarray(y)
    sel = np.abs(y) < band
    return float(nematic_tensor(np.asarray(theta)[sel])[1, 1]) if sel.any() else np.nan
