"""Local-velocity study of one run: velocity fluctuations relative to the rigid motion
of each particle's neighbours, binned by local order (paper, Figure 5)."""

import numpy as np
import xarray as xr

from .. import analysis as A
from ..domains import domain
from ..growth import mean_growth_progress
from ..io import check_complete
from .common import run_identity


def study(traj, t_min, lag=0.1, k=20):
    """Local velocity fluctuations of one run (paper, order-dependent viscous relaxation).

    Frames ``lag`` apart from ``t >= t_min``; every particle present in both gives one
    sample (v_par, v_perp, local order) relative to the rigid motion of its ``k`` nearest
    neighbours. Stored as order-binned sums (``n``, ``v_par_sq_sum``, ``v_perp_sq_sum``,
    ``order_sum`` over ``local_order``), which add up over runs, so the aggregate takes the
    low-10% and top-1% tails of the pooled samples; plus the most ordered neighbourhood of
    the last frame pair (``sketch_*``) for the figure's sketch panels.
    """
    check_complete(traj)
    cfg = traj.config
    period = domain(cfg).period_x
    pairs = A.lagged_pairs(traj, lag, t_min)
    if not pairs:
        raise ValueError(f"{traj.source}: no frames {lag} apart at or after t = {t_min}; "
                         f"'snapshot_interval' ({cfg['snapshot_interval']}) must divide the lag")
    m = len(A.local_velocity.ORDER_EDGES) - 1
    sums = {key: np.zeros(m) for key in ("n", "v_par_sq", "v_perp_sq", "order")}
    sketch = None
    for k0, k1 in pairs:
        v = A.frame_velocities(traj.frames[k0], traj.frames[k1], lag, period_x=period)
        if len(v["x"]) <= k:
            continue
        args = (v["x"], v["y"], v["vx"], v["vy"], v["theta"])
        for key, val in A.order_binned_sums(*A.local_velocity_frame(*args, k=k, period_x=period)).items():
            sums[key] += val
        sketch = (args, v["length"])
    if sketch is None:
        raise ValueError(f"{traj.source}: fewer than k + 1 = {k + 1} particles in every frame pair from t = {t_min}; "
                         "lower 'local_velocity_neighbours' or raise 'steady_state_from' / 't_end'")
    sk = A.neighbourhood_sketch(*sketch[0], sketch[1], k=k, period_x=period)
    edges = A.local_velocity.ORDER_EDGES
    u = {"units": "1"}
    ds = xr.Dataset(
        {"n": ("local_order", sums["n"], {**u, "long_name": "samples per local-order bin"}),
         "v_par_sq_sum": ("local_order", sums["v_par_sq"], {**u, "long_name": "sum of v_par^2 per bin"}),
         "v_perp_sq_sum": ("local_order", sums["v_perp_sq"], {**u, "long_name": "sum of v_perp^2 per bin"}),
         "order_sum": ("local_order", sums["order"], {**u, "long_name": "sum of local order per bin"}),
         **{f"sketch_{key}": ("member", sk[key], {**u, "long_name": f"sketch neighbourhood: {key} (director frame)"})
            for key in ("x", "y", "vx", "vy", "theta", "length")},
         "sketch_local_order": ((), sk["local_order"], {**u, "long_name": "local order of the sketch neighbourhood"}),
         "sketch_width": ((), float(traj.attrs["width"]), {**u, "long_name": "particle width W"}),
         "sketch_corner_radius": ((), float(traj.attrs["corner_radius"]), {**u, "long_name": "rod corner radius R_c"})},
        coords={"local_order": ("local_order", 0.5 * (edges[1:] + edges[:-1]), {**u, "long_name": "local scalar order"})},
    )
    ds.attrs.update(**run_identity(cfg, with_geometry=True), steady_state_from=float(t_min), lag=float(lag), k=int(k),
                    mean_growth_progress=mean_growth_progress(cfg["growth_rate_min"], cfg["growth_rate_max"]))
    return ds
