"""How deep the particles of one frame overlap: the check of MODEL.md's stiffness
criterion (median overlap at the centre at most about 2% of W).

Overlap depth of a contact, an absolute length:

- rods: ``2 R_c - |delta|``, the Hertz law's own overlap (``delta`` the distance of the
  inner frames);
- ellipses with two intersection points: ``1.5 A / |c|``, with ``A`` the lens area and
  ``|c|`` the chord; exact for a parabolic lens, the shape of every shallow overlap.  The
  lens is the segment of each ellipse cut off by the chord inside the other; an
  ellipse's segment is an affine image of a circle segment, area ``a b (t - sin t) / 2``
  with ``t`` the central angle between the chord's ends in the ellipse's unit-circle
  coordinates.

Four-point crossings and contained ellipses have no lens of this kind: their depth is
NaN and they are counted instead (``kind``).
"""

import numpy as np

from ..shapes import PAIR_CONTACT, shape as shape_of
from .pairs import frame_contacts


def _to_unit(px, py, cx, cy, theta, a, b):
    """Coordinates of points in the unit-circle frame of an ellipse."""
    ct, st = np.cos(theta), np.sin(theta)
    return (ct * (px - cx) + st * (py - cy)) / a, (-st * (px - cx) + ct * (py - cy)) / b


def _lens_part(p, q, own, other):
    """Area of the ellipse ``own`` = (cx, cy, theta, a, b) cut off by its chord pq on the
    side inside ``other``: the small segment if the middle of its arc lies in ``other``,
    else the large one (deep overlaps, where the ellipse's centre is past the chord)."""
    cx, cy, th, a, b = own
    u1, v1 = _to_unit(*p, cx, cy, th, a, b)
    u2, v2 = _to_unit(*q, cx, cy, th, a, b)
    t = np.arctan2(np.abs(u1 * v2 - v1 * u2), u1 * u2 + v1 * v2)
    small = 0.5 * a * b * (t - np.sin(t))
    # middle of the small segment's arc, back in the plane
    mu, mv = u1 + u2, v1 + v2
    norm = np.hypot(mu, mv)
    mu, mv = mu / norm, mv / norm
    ct, st = np.cos(th), np.sin(th)
    mx, my = cx + ct * a * mu - st * b * mv, cy + st * a * mu + ct * b * mv
    ou, ov = _to_unit(mx, my, *other)
    return np.where(ou * ou + ov * ov < 1.0, small, np.pi * a * b - small)


def ellipse_lens_depth(c, theta, length, width):
    """Overlap depth ``1.5 A / |c|`` of each two-point contact of ``frame_contacts``
    (NaN for the others)."""
    i, j = c["i"], c["j"]
    chord = c["measure"]
    f = np.hypot(c["fx"], c["fy"])
    with np.errstate(invalid="ignore", divide="ignore"):
        ux, uy = c["fx"] / f, c["fy"] / f  # chord normal
        half = 0.5 * chord
        p = (c["cx"] - half * uy, c["cy"] + half * ux)
        q = (c["cx"] + half * uy, c["cy"] - half * ux)
        b = 0.5 * width
        own_i = (c["x"][i], c["y"][i], theta[i], 0.5 * length[i], b)
        own_j = (c["x"][j] + c["dx"], c["y"][j], theta[j], 0.5 * length[j], b)
        area = _lens_part(p, q, own_i, own_j) + _lens_part(p, q, own_j, own_i)
        depth = 1.5 * area / chord
    return np.where(c["kind"] == PAIR_CONTACT, depth, np.nan)


def frame_overlaps(x, y, theta, length, shape, a_d, period_x=None):
    """Every contact of one frame with its overlap ``depth`` (absolute length, NaN where
    the shape's depth is undefined), ``measure`` (the engine's bounded contact measure),
    ``kind`` and contact point ``cx, cy`` (``frame_contacts``)."""
    theta = np.asarray(theta, dtype=float)
    length = np.asarray(length, dtype=float)
    c = frame_contacts(x, y, theta, length, shape, a_d, period_x)
    if shape_of(shape).name == "ellipse":
        width, _rc = shape_of(shape).sizes(a_d)
        c["depth"] = ellipse_lens_depth(c, theta, length, width)
    else:
        c["depth"] = c["measure"].copy()
    return c
