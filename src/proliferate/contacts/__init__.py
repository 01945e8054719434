"""Contact geometry and force laws for rounded rectangles ("rods") and ellipses.

Nothing is compiled at import; each numba kernel compiles on first use and is cached
on disk (set ``NUMBA_DISABLE_JIT=1`` to run pure Python, ``NUMBA_CACHE_DIR`` to move the
cache).
"""

from .ellipse import ellipse_intersections
from .forces import ellipse_force, rod_force
from .rounded_rect import rounded_rect_contact, rounded_rect_contact_normal

__all__ = [
    "ellipse_intersections",
    "ellipse_force",
    "rod_force",
    "rounded_rect_contact",
    "rounded_rect_contact_normal",
]
