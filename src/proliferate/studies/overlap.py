"""Overlap study of one run: how deep the particles overlapped over the statistics
window, checked against MODEL.md's stiffness criterion.

The criterion (stated before any run was measured against it, MODEL.md and
docs/model.md): the median overlap depth of the contacts within ``band`` of the centre
at most ``median_bound`` (2% of W), the largest anywhere at most ``largest_bound``
(10% of W), and no contact past the shape's deep limit (rod frames interpenetrating, an
ellipse inside another).  A run outside it is flagged (``overlap_ok = 0``) and the claims
report names it.  Depths are those of ``analysis.overlap``.
"""

import numpy as np
import xarray as xr

from ..analysis.overlap import frame_overlaps
from ..domains import domain
from ..shapes import PAIR_CROSSING4, PAIR_DEEP, shape as shape_of
from .common import run_identity, steady_frames

MEDIAN_BOUND = 0.02
LARGEST_BOUND = 0.10
# a contact with a partner younger than this (growth progress g) is counted apart:
# an ellipse's daughters stand up to 0.067 W out of their mother's outline at birth
# (MODEL.md's division rule), an overlap no stiffness removes
NEWBORN_G = 0.05


def study(traj, t_min, band, median_bound=MEDIAN_BOUND, largest_bound=LARGEST_BOUND):
    """Overlap statistics of the frames with ``t >= t_min``, depths in units of W."""
    cfg = traj.config
    dom = domain(cfg)
    sh = shape_of(cfg["shape"])
    W, _rc = sh.sizes(cfg["aspect"])
    centre, everywhere, measures, youngest = [], [], [], []
    kinds = {PAIR_DEEP: 0, PAIR_CROSSING4: 0}
    frames = steady_frames(traj, t_min)
    for _t, f in frames:
        c = frame_overlaps(f["x"], f["y"], f["theta"], f["length"], cfg["shape"], cfg["aspect"], dom.period_x)
        depth = c["depth"] / W
        centre.append(depth[dom.centre_mask(c["cx"], c["cy"], band)])
        everywhere.append(depth)
        measures.append(c["measure"] / W)
        g = np.asarray(f["g"], dtype=float)
        youngest.append(np.minimum(g[c["i"]], g[c["j"]]))
        for k in kinds:
            kinds[k] += int(np.count_nonzero(c["kind"] == k))
    centre = np.concatenate(centre)
    centre = centre[np.isfinite(centre)]
    everywhere = np.concatenate(everywhere)
    measures = np.concatenate(measures)
    youngest = np.concatenate(youngest)
    beyond = np.isfinite(everywhere) & (everywhere > largest_bound)

    def stat(fn, values):
        return float(fn(values)) if len(values) else np.nan

    largest = stat(np.nanmax, everywhere[np.isfinite(everywhere)])
    median = stat(np.median, centre)
    deep = kinds[PAIR_DEEP]
    ok = bool(median <= median_bound and largest <= largest_bound and deep == 0)
    u = {"units": "W"}
    region = "within the centre band" if not dom.radial else "within centre_band of the centre"
    ds = xr.Dataset({
        "overlap_median": ((), median, {**u, "long_name": f"median overlap depth of the contacts {region}"}),
        "overlap_p95": ((), stat(lambda v: np.percentile(v, 95), centre), {**u, "long_name": f"95th percentile of the overlap depth {region}"}),
        "overlap_max_centre": ((), stat(np.max, centre), {**u, "long_name": f"largest overlap depth {region}"}),
        "overlap_max": ((), largest, {**u, "long_name": "largest overlap depth anywhere"}),
        "measure_max": ((), stat(np.max, measures), {**u, "long_name": f"largest contact measure anywhere ({sh.contact_measure}, bounded by {sh.contact_measure_key})"}),
        "n_contacts_centre": ((), int(len(centre)), {"units": "1", "long_name": f"contacts {region}, summed over the frames"}),
        "n_contacts": ((), int(np.count_nonzero(np.isfinite(everywhere))), {"units": "1", "long_name": "contacts with a depth anywhere, summed over the frames"}),
        "n_beyond_largest": ((), int(np.count_nonzero(beyond)), {"units": "1", "long_name": f"contacts deeper than {largest_bound:g} W anywhere, summed over the frames"}),
        "n_beyond_largest_newborn": ((), int(np.count_nonzero(beyond & (youngest < NEWBORN_G))), {"units": "1", "long_name": f"of those, contacts with a partner of growth progress g < {NEWBORN_G:g} (just born)"}),
        "n_deep": ((), deep, {"units": "1", "long_name": f"deep contacts ({sh.deep_counter[2:].replace('_', ' ')}), summed over the frames"}),
        "n_crossing4": ((), kinds[PAIR_CROSSING4], {"units": "1", "long_name": "four-point crossings (ellipses), summed over the frames"}),
        "n_frames": ((), len(frames), {"units": "1", "long_name": "frames of the statistics window"}),
        "overlap_ok": ((), int(ok), {"units": "1", "long_name": f"1 if median <= {median_bound:g} W at the centre, largest <= {largest_bound:g} W and no deep contact, else 0"}),
    })
    ds.attrs.update(**run_identity(cfg, with_geometry=True, with_config=True), steady_state_from=float(t_min),
                    centre_band=float(band), median_bound=float(median_bound), largest_bound=float(largest_bound))
    return ds
