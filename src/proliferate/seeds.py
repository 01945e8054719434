"""Statistics over the ``seed`` axis of an aggregate, shared by the aggregates that store
them (``studies.aggregate``) and the claims report that reads them (``claims``); kept
apart from both so that the report imports neither the analyses nor numba."""

import numpy as np


def seed_count(da):
    """How many seeds have a finite value, per point."""
    return np.isfinite(da).sum("seed")


def seed_spread(da):
    """Standard deviation between seeds (ddof = 1; NaN with fewer than two finite)."""
    return da.std("seed", skipna=True, ddof=1).where(seed_count(da) >= 2)
