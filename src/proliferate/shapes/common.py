"""What every shape shares: the fixed width, the length law, the shape record.

Units: a rod's birth area is 1, so the fixed width is ``W = sqrt(2 / a_d)`` for every
shape.  The length along the growth axis is ``L(g) = (1 + g) a_d W / 2``; the aspect
ratio ``L/W`` is linear in the growth progress ``g``.
"""

import dataclasses

import numpy as np

from .._numba import jit

# What a pair kernel says about a pair (the engine counts them).
PAIR_NONE, PAIR_CONTACT, PAIR_DEEP, PAIR_CROSSING4 = 0, 1, 2, 3


@jit()
def width_from_aspect(a_d):
    """Fixed width W: a newborn rod of division aspect a_d has area 1."""
    return np.sqrt(2.0 / a_d)


@jit()
def particle_length(g, a_d, width):
    return (1.0 + g) * a_d * width * 0.5


def growth_progress(length, a_d, width):
    """Inverse of ``particle_length``: g of a particle of the given length."""
    return np.asarray(length, dtype=float) / (a_d * width / 2.0) - 1.0


def ensemble_aspect(a_d, mean_g):
    """a_e = (1 + <g>) a_d / 2, with <g> from the run's growth-rate bounds
    (``growth.mean_growth_progress``)."""
    return (1.0 + mean_g) * a_d / 2.0


# The stiffness keys were chosen and checked at a_d <= 4 (docs/model.md, *Stiffness*).
# Above it both shapes' contacts carry more load at the same pressure (a longer side pressed
# at one point for rods; sharper tips, curvature radius ~ 1/a_d, for ellipses) and their
# overlaps outgrow the criterion at the key's value (config/aspect_extremes.yaml). Both keys
# are scaled by a_d / 4 there: linear, because the rods' median depth at a_d 8 answered a
# stiffer key only like Y^-0.36 (not Hertz's Y^-2/3), so that holding it at its a_d = 4 value
# takes about Y ~ a_d; the ellipses' tip tail goes like 1/k_e^2 (docs/overlap_tail.md) and
# needs about 1.5x at a_d 8. Checked at a_d 6 and 8 (docs/aspect_extremes_overlap.md).
ASPECT_REFERENCE = 4.0


def long_aspect_stiffness(a_d):
    """Factor on a shape's stiffness key at division aspect a_d: 1 up to 4 (every a_d of the
    default grid, bit for bit), a_d / 4 above."""
    return max(1.0, float(a_d) / ASPECT_REFERENCE)


@dataclasses.dataclass(frozen=True)
class Shape:
    """One particle shape: its geometry, its kernels and its config keys.

    ``body(L, W, R_c) -> (hx, hy, A, J, r_b)`` (numba): the half-extents the pair kernel
    takes, area, polar moment about the centre and bounding radius.  ``pair`` and
    ``wall_side`` are the numba contact kernels (called through ``shapes.kernels``).
    """

    name: str
    code: int  # the integer of the one numba switch (shapes.kernels)
    noun: str  # "rods", for messages
    corner_radius: object  # (a_d, W) -> R_c; 0 for shapes without corners
    body: object
    area_of: object  # (L, W, R_c) -> A, numba, works on arrays of L too
    outline: object  # (x, y, theta, L, W, R_c) -> (k, 2) polygon
    parameters: dict  # config keys the shape owns
    stiffness_key: str
    contact_measure_key: str  # the config key bounding the contact measure, in W
    contact_measure: str  # what the measure is, for messages
    deep_counter: str  # the trajectory counter of its deep contacts
    hexagonal_packing: bool  # how the benchmark lays out a dense scene
    aspect_stiffness: object  # a_d -> factor on the stiffness key (docs/model.md, *Stiffness*)
    birth_protrusion: object  # a_d -> how far a daughter stands out of its mother at birth, in W

    def sizes(self, a_d):
        """Fixed width W and corner radius R_c of a run of division aspect a_d."""
        width = float(width_from_aspect(a_d))
        return width, float(self.corner_radius(a_d, width))

    def area(self, length, a_d):
        """Areas of particles of the given lengths (the engine's own formula)."""
        W, rc = self.sizes(a_d)
        return self.area_of(np.asarray(length, dtype=float), W, rc)

    def bounding_radius(self, length, a_d):
        W, rc = self.sizes(a_d)
        return self.body(length, W, rc)[4]

    def interaction_range(self, a_d):
        """Largest centre distance at which two particles of a run can touch: twice the
        bounding radius just before division (1% margin for g slightly above 1)."""
        W, rc = self.sizes(a_d)
        return 2.0 * self.body(1.01 * a_d * W, W, rc)[4]
