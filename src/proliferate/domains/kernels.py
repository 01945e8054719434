"""The one place the numba kernels branch on the domain: whether a particle stays
(removal at open boundaries).  A new domain adds one branch here."""

import numpy as np

from .._numba import jit
from .common import CHANNEL, DISK


@jit(inline="always")
def keeps(domain, x, y, size):
    """Whether a particle at (x, y) stays in the domain; ``size`` is the domain's
    ``removal_size()`` (channel: half length, disk: radius)."""
    if domain == CHANNEL:
        return abs(y) <= size
    if domain == DISK:
        return x * x + y * y <= size * size
    return True


@jit()
def wrap_x(x, period):
    """x (a number or an array) wrapped into [-period/2, period/2): the one periodic
    wrap of the package (positions, and minimum-image offsets alike)."""
    return x - period * np.floor(x / period + 0.5)
