"""Helpers that feed trajectory frames (``proliferate.io.read_trajectory``) to the
per-frame functions: matched frame pairs and finite-difference velocities."""

import numpy as np

from .flow import displacement, match_frames


def lagged_pairs(traj, lag, t_min=0.0):
    """Indices (k0, k1) of frames ``lag`` apart (to within 1e-6), both at or after t_min."""
    t = np.asarray(traj.time)
    out = []
    for k0, t0 in enumerate(t):
        if t0 < t_min - 1e-9:
            continue
        k1 = int(np.argmin(np.abs(t - (t0 + lag))))
        if abs(t[k1] - t0 - lag) < 1e-6:
            out.append((k0, k1))
    return out


def frame_velocities(frame0, frame1, tau, period_x=None):
    """Matched particles of two frames: midpoint positions, velocities, angles.

    Returns a dict with ``x, y, vx, vy, theta, length`` (midpoints, minimum image across
    a periodic side; angles and lengths of the first frame).
    """
    i0, i1 = match_frames(frame0, frame1)
    x0 = np.asarray(frame0["x"], float)[i0]
    y0 = np.asarray(frame0["y"], float)[i0]
    dx, dy = displacement(x0, y0, np.asarray(frame1["x"], float)[i1], np.asarray(frame1["y"], float)[i1], period_x)
    return {
        "x": x0 + 0.5 * dx, "y": y0 + 0.5 * dy, "vx": dx / tau, "vy": dy / tau,
        "theta": np.asarray(frame0["theta"], float)[i0], "length": np.asarray(frame0["length"], float)[i0],
        "x0": x0, "y0": y0, "x1": x0 + dx, "y1": y0 + dy,
    }
