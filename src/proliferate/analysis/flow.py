"""Expansion flow and deviations from it (paper, section on microdomains).

Velocities are finite differences between two frames ``tau`` apart, of the particles
present in both (matched by id), attributed to the midpoint positions
``m_i = (x_i^t + x_i^{t+tau}) / 2``:

    d_r v_r = < (x_i^{t+tau} - x_i^t) . e_r / (tau |m_i|) >,   e_r = m_i / |m_i|
    v_dev   = < | v_i - (d_r v_r) m_i | >,                      v_i = (x^{t+tau} - x^t) / tau

so a linear radial field ``v = a x`` gives ``d_r v_r = a`` and ``v_dev = 0`` exactly.
Mean field: ``d_r v_r = Lambda / 2`` in the disk, ``d v_y / d y = Lambda`` in the channel.
"""

import numpy as np


def match_frames(frame0, frame1):
    """Indices (i0, i1) of the particles present in both frames (by id)."""
    ids0 = np.asarray(frame0["id"])
    ids1 = np.asarray(frame1["id"])
    common, i0, i1 = np.intersect1d(ids0, ids1, assume_unique=True, return_indices=True)
    return i0, i1


def displacement(x0, y0, x1, y1, period_x=None):
    dx = np.asarray(x1, float) - np.asarray(x0, float)
    if period_x:
        dx -= period_x * np.round(dx / period_x)
    return dx, np.asarray(y1, float) - np.asarray(y0, float)


def radial_flow(x0, y0, x1, y1, tau):
    """(d_r v_r, v_dev) for matched positions at t and t + tau (disk, centre at 0)."""
    dx, dy = displacement(x0, y0, x1, y1)
    mx = 0.5 * (np.asarray(x0) + np.asarray(x1))
    my = 0.5 * (np.asarray(y0) + np.asarray(y1))
    r = np.hypot(mx, my)
    ok = r > 0
    drvr = float(np.mean((dx[ok] * mx[ok] + dy[ok] * my[ok]) / (tau * r[ok] ** 2)))
    vx, vy = dx / tau, dy / tau
    vdev = float(np.mean(np.hypot(vx - drvr * mx, vy - drvr * my)))
    return drvr, vdev


def channel_flow(y0, y1, tau):
    """d v_y / d y: least-squares slope of v_y against the midpoint y (channel)."""
    y0 = np.asarray(y0, float)
    y1 = np.asarray(y1, float)
    m = 0.5 * (y0 + y1)
    v = (y1 - y0) / tau
    return float(np.polyfit(m, v, 1)[0])
