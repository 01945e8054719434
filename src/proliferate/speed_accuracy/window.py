"""When is a run steady?  The statistics window of one scene, measured on its own run
(issue 11: ``config/paper.yaml`` needs a window measured at its own scale, not carried
over from the default one).

The run's quantities (:data:`QUANTITIES`: the channel's Q_yy and stress anisotropy of
the centre band, the disk's v_dev and global order) and its particle count are averaged
over windows ``(end - span, end]``.  The disk's correlation length is left out: a
window's fit of it has no spread over frames to judge a change by, and a fixed relative
tolerance on it called windows unsettled that agreed in everything else.  A window has
*settled* when each quantity is within the tolerance of the last window's value: for a
quantity with a spread over the window's frames, ``2 sqrt(s^2 + s_last^2)``; otherwise
``relative`` times the last value (the particle count always so).  The steady state
starts at the start of the earliest window from which every window has settled.  The
last window is the reference, so the answer is only as good as the run is long:
:func:`steady_from` says so when even the window before the last has not settled (no
plateau yet), and it never decides on an incomplete run.
"""

import dataclasses

import numpy as np
import xarray as xr

from ..studies.common import disagreement
from .scene import scene_statistics

# the quantities a window is judged by: those with a spread over the window's frames
QUANTITIES = {"channel": ("Q_yy", "stress_anisotropy"), "disk": ("v_dev", "xi_global")}


def window_table(traj, window_ends, span, band):
    """``scene.scene_statistics`` of a trajectory (complete or not) plus its mean
    particle count per window (``n_particles``).  The studies refuse an incomplete run
    (its statistics would pass for the run's); here each window ends within the frames
    there are, so they are read as they stand, and ``complete`` says which it was."""
    if len(window_ends) and max(window_ends) > float(traj.time[-1]) + 1e-9:
        raise ValueError(f"{traj.source}: a window ends at {max(window_ends):g}, after its last frame "
                         f"(t = {float(traj.time[-1]):g})")
    as_read = dataclasses.replace(traj, attrs={**traj.attrs, "complete": "true"})
    ds = scene_statistics(as_read, window_ends, span, band, require_complete=False)
    t = np.asarray(traj.time)
    n = np.asarray(traj.n_particles, dtype=float)
    counts = [n[(t > end - span + 1e-9) & (t <= end + 1e-9)].mean() for end in window_ends]
    ds["n_particles"] = ("window_end", np.array(counts))
    ds.attrs["complete"] = int(traj.complete)
    return ds


def settled(ds, relative=0.05):
    """Per window end: whether every quantity and the particle count lie within the
    tolerance (module docstring) of the last window's."""
    # a quantity the last window lacks (an unresolved fit) cannot be a reference; one an
    # earlier window lacks leaves that window unsettled (NaN compares false)
    names = [q for q in QUANTITIES[ds.attrs["geometry"]] if q in ds and np.isfinite(ds[q].values[-1])]
    ok = np.ones(ds.sizes["window_end"], dtype=bool)
    for q in names + ["n_particles"]:
        v = ds[q].values
        s = ds[f"{q}_time_std"].values if f"{q}_time_std" in ds else None
        if s is not None and np.isfinite(s[-1]):
            ok &= np.array([disagreement(v[k], s[k], v[-1], s[-1]) <= 1.0 for k in range(len(v))])
        else:
            ok &= np.abs(v - v[-1]) <= relative * abs(v[-1])
    return xr.DataArray(ok, coords={"window_end": ds["window_end"]}, dims="window_end")


def steady_from(ds, relative=0.05):
    """(start of the steady state, reason): the start of the earliest window from which
    every window has settled, or (None, why not)."""
    if not ds.attrs.get("complete", 1):
        return None, "the run is not complete: its last window is no reference"
    ok = settled(ds, relative).values
    if len(ok) < 3 or not ok[-2]:
        return None, "no plateau: the window before the last has not settled (run longer)"
    k = len(ok) - 1
    while k > 0 and ok[k - 1]:
        k -= 1
    return float(ds["window_end"].values[k] - ds.attrs["span"]), "settled from there to the end"
