"""Packing study of one run: packing fraction against local order in square boxes
wholly inside the domain (paper, Figure 4)."""

import logging

import numpy as np
import xarray as xr

from .. import analysis as A
from ..domains import domain
from .common import run_identity, steady_frames

log = logging.getLogger("proliferate")

XI_EDGES = np.linspace(0.0, 1.0, 21)
PHI_EDGES = np.linspace(0.0, 1.3, 66)  # phi may exceed 1 under compression
MAX_SAMPLES = 4000


def study(traj, t_min, box=15.0):
    """Order-dependent packing of one run: every box x frame pair (xi, phi) for t >= t_min.

    ``count(xi, phi)``: histogram on fixed bins (``XI_EDGES``, ``PHI_EDGES``);
    ``phi_sum(xi)`` and ``n(xi)`` for the mean packing per order bin; ``sample_xi``,
    ``sample_phi``: up to ``MAX_SAMPLES`` pairs (NaN-padded) for point clouds.
    """
    cfg = traj.config
    dom = domain(cfg)
    period = dom.period_x
    phis, xis = [], []
    frames = steady_frames(traj, t_min)
    if all(len(dom.packing_boxes(box, f)) == 0 for _t, f in frames):
        log.warning("%s: no %g x %g packing box fits in the domain; the run adds no packing samples "
                    "(Figure 4 needs channels and disks of at least that size)", traj.source, box, box)
    for _t, f in frames:
        corners = dom.packing_boxes(box, f)  # a domain's regions may follow the particles
        if len(corners) == 0:
            continue
        areas = A.particle_areas(f["length"], cfg["shape"], cfg["aspect"])
        phi, xi, count = A.box_packing(f["x"], f["y"], f["theta"], areas, corners, box, period_x=period)
        ok = count > 0
        phis.append(phi[ok])
        xis.append(xi[ok])
    phi = np.concatenate(phis) if phis else np.zeros(0)
    xi = np.concatenate(xis) if xis else np.zeros(0)
    hist, _, _ = np.histogram2d(xi, phi, bins=[XI_EDGES, PHI_EDGES])
    k = np.clip(np.digitize(xi, XI_EDGES) - 1, 0, len(XI_EDGES) - 2)
    n = np.bincount(k, minlength=len(XI_EDGES) - 1)
    phi_sum = np.bincount(k, weights=phi, minlength=len(XI_EDGES) - 1)
    samples = np.full((2, MAX_SAMPLES), np.nan)
    m = min(len(phi), MAX_SAMPLES)
    samples[0, :m], samples[1, :m] = xi[:m], phi[:m]
    u = {"units": "1"}
    ds = xr.Dataset(
        {"count": (("xi", "phi"), hist, {**u, "long_name": "boxes per (order, packing) bin"}),
         "n": ("xi", n.astype(float), {**u, "long_name": "boxes per order bin"}),
         "phi_sum": ("xi", phi_sum, {**u, "long_name": "sum of packing fractions per order bin"}),
         "sample_xi": ("sample", samples[0], {**u, "long_name": "box order xi (sample)"}),
         "sample_phi": ("sample", samples[1], {**u, "long_name": "box packing fraction (sample)"})},
        coords={"xi": ("xi", 0.5 * (XI_EDGES[1:] + XI_EDGES[:-1]), {**u, "long_name": "box scalar order"}),
                "phi": ("phi", 0.5 * (PHI_EDGES[1:] + PHI_EDGES[:-1]), {**u, "long_name": "box packing fraction"})},
    )
    outside = int(np.sum((phi < PHI_EDGES[0]) | (phi > PHI_EDGES[-1])))
    if outside:
        log.warning("%s: %d boxes with packing fraction outside [%g, %g] are not in the histogram",
                    traj.source, outside, PHI_EDGES[0], PHI_EDGES[-1])
    ds.attrs.update(**run_identity(cfg, with_geometry=True), box=float(box), steady_state_from=float(t_min), n_boxes=int(len(phi)), n_outside_histogram=outside)
    return ds
