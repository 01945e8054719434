"""Stress from the per-particle contact virial (MODEL.md, Observables).

A region's stress tensor is ``sigma = sum_{i in region} s_i / area`` with
``s_i = sum_j (c_ij - r_i) (x) F_ij``: negative (compressive) under repulsion.  Friction
``zeta = 1``; figures show stresses normalised, so the unit cancels.
"""

import numpy as np


def region_stress(sxx, syy, sxy, area, mask=None):
    """(sigma_xx, sigma_yy, sigma_xy) of the particles in ``mask`` over ``area``."""
    m = slice(None) if mask is None else np.asarray(mask)
    return (float(np.sum(np.asarray(sxx)[m]) / area), float(np.sum(np.asarray(syy)[m]) / area),
            float(np.sum(np.asarray(sxy)[m]) / area))


def channel_centre_stress(y, sxx, syy, sxy, channel_width, band):
    """Stress of the central band |y| < band of a channel of width ``channel_width``."""
    mask = np.abs(np.asarray(y)) < band
    return region_stress(sxx, syy, sxy, channel_width * 2 * band, mask)


def stress_profile(y, sxx, syy, channel_width, edges):
    """sigma_xx(y), sigma_yy(y) in bins of y (``edges``); mean field: sigma_yy a parabola."""
    y = np.asarray(y)
    edges = np.asarray(edges, dtype=float)
    idx = np.digitize(y, edges) - 1
    nb = len(edges) - 1
    ok = (idx >= 0) & (idx < nb)
    area = channel_width * np.diff(edges)
    sx = np.bincount(idx[ok], weights=np.asarray(sxx)[ok], minlength=nb) / area
    sy = np.bincount(idx[ok], weights=np.asarray(syy)[ok], minlength=nb) / area
    return sx, sy
