"""What the per-run studies share: the steady-state frames and the run's identity."""

import json

import numpy as np

from ..io import check_complete


def steady_frames(traj, t_min, t_max=np.inf):
    """(t, frame) of the frames with t_min <= t <= t_max, of a complete run only."""
    check_complete(traj)
    frames = [(t, f) for t, f in zip(traj.time, traj.frames) if t_min - 1e-9 <= t <= t_max + 1e-9]
    if not frames:
        raise ValueError(
            f"{traj.source}: no frame at or after steady_state_from = {t_min} (the run ends at t = {traj.time[-1]:.4g}); "
            "lower 'steady_state_from' or raise 't_end'"
        )
    return frames


def run_identity(cfg, with_geometry=False, with_config=False):
    """The attributes that place a per-run dataset in the grid."""
    out = dict(shape=cfg["shape"], aspect=float(cfg["aspect"]), seed=int(cfg["seed"]))
    if with_geometry:
        out["geometry"] = cfg["geometry"]
    if with_config:
        out["source_config"] = json.dumps(cfg, sort_keys=True)
    return out


def disagreement(m1, s1, m2, s2):
    """How far two window means lie apart in units of what two equally steady windows
    may differ by, ``2 sqrt(s1^2 + s2^2)`` (s: each window's spread over its frames):
    above 1 they disagree.  The one criterion of ``window_drift`` and of
    ``speed_accuracy.window``."""
    tol = 2.0 * np.sqrt(s1 * s1 + s2 * s2)
    d = abs(m1 - m2)
    return d / tol if tol > 0 else (0.0 if d == 0 else np.inf)


def window_drift(times, values):
    """How far the second half (in time) of a window's samples lies from the first, signed
    (positive: rising), in the units of ``disagreement``: beyond +-1 the run still changes
    in its window, or (one seed) fluctuates slower than it.  The sign lets several seeds
    tell a drift they share from fluctuations, whose signs differ
    (``claims.drifting_runs``).  NaN with fewer than two samples in a half."""
    times, values = np.asarray(times, float), np.asarray(values, float)
    mid = 0.5 * (times.min() + times.max()) if len(times) else 0.0
    a, b = values[times <= mid], values[times > mid]
    if len(a) < 2 or len(b) < 2:
        return np.nan
    return float(np.copysign(disagreement(a.mean(), a.std(), b.mean(), b.std()), b.mean() - a.mean()))


def add_window_drifts(ds, drift):
    """Store each quantity's ``window_drift`` as the scalar ``NAME_drift`` (the claims
    report marks a run whose window drifts, ``claims.drifting_runs``)."""
    for name, value in drift.items():
        long_name = (f"{name}: second half of the window against the first, signed (positive: rising), "
                     "in units of 2 sqrt(s1^2 + s2^2); beyond +-1 the window is not steady")
        ds[f"{name}_drift"] = ((), value, {"long_name": long_name, "units": "1"})
