"""Particle shapes: one module per shape (``rod``, ``ellipse``), registered here.

Each shape module owns its geometry (corner radius, area, polar moment, bounding
radius, outline polygon), its pair and wall kernels and its config keys, and exports
one :class:`Shape` record.  Python code asks :func:`shape` for the record; numba
kernels switch on ``Shape.code`` in ``shapes.kernels`` only.

Adding a shape: a module like ``rod.py``, one line in ``SHAPES`` below, one branch per
function in ``kernels.py``.
"""

from ..param import ConfigError
from . import ellipse, rod
from .common import (
    PAIR_CONTACT, PAIR_CROSSING4, PAIR_DEEP, PAIR_NONE, Shape, ensemble_aspect, growth_progress,
    particle_length, width_from_aspect,
)

SHAPES = {s.name: s for s in (rod.SHAPE, ellipse.SHAPE)}
NAMES = tuple(SHAPES)


def shape(name):
    """The registered shape called ``name``."""
    try:
        return SHAPES[str(name)]
    except KeyError:
        raise ConfigError(f"config key 'shape': {name!r} is not allowed; allowed values: {', '.join(NAMES)}") from None


__all__ = [
    "NAMES", "PAIR_CONTACT", "PAIR_CROSSING4", "PAIR_DEEP", "PAIR_NONE", "SHAPES", "Shape",
    "ensemble_aspect", "growth_progress", "particle_length", "shape", "width_from_aspect",
]
