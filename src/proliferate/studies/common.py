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
