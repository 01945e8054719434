"""Contact geometry and force laws for rounded rectangles ("rods") and ellipses.

Every particle of this API is one tuple, in one order for both shapes:
``(x, y, theta, length, width)``, rods with their ``corner_radius`` appended.

Nothing is compiled at import; each numba kernel compiles on first use and is cached
on disk (set ``NUMBA_DISABLE_JIT=1`` to run pure Python, ``NUMBA_CACHE_DIR`` to move the
cache).
"""

from .ellipse import ellipse_crossings
from .forces import ellipse_contact_force, rod_contact_force
from .rounded_rect import rounded_rect_contact, rounded_rect_contact_normal

__all__ = [
    "ellipse_crossings",
    "ellipse_contact_force",
    "rod_contact_force",
    "rounded_rect_contact",
    "rounded_rect_contact_normal",
]
