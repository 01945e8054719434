"""Order-dependent packing fraction (paper: boxes of 15 x 15).

For each square box wholly inside the domain (``Domain.packing_boxes``): packing fraction
``phi = (sum of the areas of the particles whose centres lie in the box) / box^2``
(it may exceed 1 under compression) and the scalar order ``xi`` of those particles.
"""

import numpy as np

from ..domains.kernels import wrap_x
from ..shapes import shape as shape_of
from .order import scalar_order


def particle_areas(length, shape, a_d):
    """Areas of particles of the given lengths (the engine's own area formulas)."""
    return shape_of(shape).area(length, a_d)


def box_packing(x, y, theta, areas, corners, box=15.0, period_x=None):
    """(phi, xi, count) per box; ``xi`` NaN for an empty box."""
    x = np.asarray(x, dtype=float)
    if period_x:
        x = wrap_x(x, float(period_x))
    y = np.asarray(y, dtype=float)
    theta = np.asarray(theta, dtype=float)
    areas = np.asarray(areas, dtype=float)
    phi = np.empty(len(corners))
    xi = np.empty(len(corners))
    count = np.empty(len(corners), dtype=int)
    for k, (bx, by) in enumerate(corners):
        sel = (x >= bx) & (x < bx + box) & (y >= by) & (y < by + box)
        phi[k] = areas[sel].sum() / box**2
        xi[k] = scalar_order(theta[sel]) if sel.any() else np.nan
        count[k] = sel.sum()
    return phi, xi, count
