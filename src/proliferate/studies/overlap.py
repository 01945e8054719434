"""Overlap study of one run: how deep the particles overlapped over the statistics
window, checked against MODEL.md's stiffness criterion.

The criterion (stated before any run was measured against it, MODEL.md and
docs/model.md): the median overlap depth of the contacts within ``band`` of the centre
at most ``median_bound`` (2% of W), the largest anywhere at most ``largest_bound``
(10% of W), and no contact past the shape's deep limit (rod frames interpenetrating, an
ellipse inside another).  A run outside it is flagged (``overlap_ok = 0``) and the claims
report names it.  Depths are those of ``analysis.overlap``.

Contacts with a partner just born (``g < NEWBORN_G``) are held to the largest bound plus
the shape's birth protrusion (``Shape.birth_protrusion``: how far MODEL.md's division sets
a daughter out of its mother's outline; 0 for rods, 0.04-0.10 W for ellipses): a
neighbour pressed against the mother at the bound overlaps the daughter by that much more
at once, whatever the stiffness (docs/model.md, *Stiffness*).  With a division angle kick
the daughters are not where that bound assumes, and the plain bound applies to them too.
Both largest depths, and the counts beyond the plain bound, are reported.
"""

import numpy as np
import xarray as xr

from ..analysis.overlap import frame_overlaps
from ..domains import domain
from ..shapes import PAIR_CROSSING4, PAIR_DEEP, shape as shape_of
from .common import run_identity, steady_frames

MEDIAN_BOUND = 0.02
LARGEST_BOUND = 0.10
# a contact with a partner younger than this (growth progress g) is held to the bound plus
# the birth protrusion: an ellipse's daughters stand up to 0.10 W out of their mother's
# outline at birth (MODEL.md's division rule), an overlap no stiffness removes
NEWBORN_G = 0.05


def newborn_largest_bound(cfg, largest_bound=LARGEST_BOUND):
    """The bound on contacts with a just-born partner, in W: the plain bound plus how far
    the division sets a daughter out of its mother (none with a division angle kick)."""
    if float(cfg.get("division_angle_noise", 0.0)) > 0.0:
        return float(largest_bound)
    return float(largest_bound) + shape_of(cfg["shape"]).birth_protrusion(float(cfg["aspect"]))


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
    finite = np.isfinite(everywhere)  # four-point crossings and containments have no depth
    newborn = youngest < NEWBORN_G
    beyond = finite & (everywhere > largest_bound)

    def stat(fn, values):
        return float(fn(values)) if len(values) else np.nan

    largest = stat(np.max, everywhere[finite])
    largest_settled = stat(np.max, everywhere[finite & ~newborn])
    largest_newborn = stat(np.max, everywhere[finite & newborn])
    newborn_bound = newborn_largest_bound(cfg, largest_bound)
    median = stat(np.median, centre)
    deep = kinds[PAIR_DEEP]
    # a NaN (no such contact) breaks no bound; the median's NaN (no contact at the centre) does
    ok = bool(median <= median_bound and not largest_settled > largest_bound
              and not largest_newborn > newborn_bound and deep == 0)
    u = {"units": "W"}
    region = "within the centre band" if not dom.radial else "within centre_band of the centre"
    ds = xr.Dataset({
        "overlap_median": ((), median, {**u, "long_name": f"median overlap depth of the contacts {region}"}),
        "overlap_p95": ((), stat(lambda v: np.percentile(v, 95), centre), {**u, "long_name": f"95th percentile of the overlap depth {region}"}),
        "overlap_max_centre": ((), stat(np.max, centre), {**u, "long_name": f"largest overlap depth {region}"}),
        "overlap_max": ((), largest, {**u, "long_name": "largest overlap depth anywhere"}),
        "overlap_max_settled": ((), largest_settled, {**u, "long_name": f"largest overlap depth anywhere between particles of g >= {NEWBORN_G:g} (bound: largest_bound)"}),
        "overlap_max_newborn": ((), largest_newborn, {**u, "long_name": f"largest overlap depth anywhere with a partner of g < {NEWBORN_G:g} (just born; bound: newborn_bound)"}),
        "newborn_bound": ((), newborn_bound, {**u, "long_name": "bound on contacts with a just-born partner: largest_bound plus the birth protrusion of the shape at this a_d"}),
        "measure_max": ((), stat(np.max, measures), {**u, "long_name": f"largest contact measure anywhere ({sh.contact_measure}, bounded by {sh.contact_measure_key})"}),
        "n_contacts_centre": ((), int(len(centre)), {"units": "1", "long_name": f"contacts {region}, summed over the frames"}),
        "n_contacts": ((), int(np.count_nonzero(finite)), {"units": "1", "long_name": "contacts with a depth anywhere, summed over the frames"}),
        "n_beyond_largest": ((), int(np.count_nonzero(beyond)), {"units": "1", "long_name": f"contacts deeper than {largest_bound:g} W anywhere, summed over the frames"}),
        "n_beyond_largest_newborn": ((), int(np.count_nonzero(beyond & newborn)), {"units": "1", "long_name": f"of those, contacts with a partner of growth progress g < {NEWBORN_G:g} (just born)"}),
        "n_deep": ((), deep, {"units": "1", "long_name": f"deep contacts ({sh.deep_counter[2:].replace('_', ' ')}), summed over the frames"}),
        "n_crossing4": ((), kinds[PAIR_CROSSING4], {"units": "1", "long_name": "four-point crossings (ellipses), summed over the frames"}),
        "n_frames": ((), len(frames), {"units": "1", "long_name": "frames of the statistics window"}),
        "overlap_ok": ((), int(ok), {"units": "1", "long_name": f"1 if median <= {median_bound:g} W at the centre, largest <= {largest_bound:g} W between settled particles, largest <= newborn_bound with a just-born partner and no deep contact, else 0"}),
    })
    ds.attrs.update(**run_identity(cfg, with_geometry=True, with_config=True), steady_state_from=float(t_min),
                    centre_band=float(band), median_bound=float(median_bound), largest_bound=float(largest_bound), newborn_g=NEWBORN_G)
    return ds
