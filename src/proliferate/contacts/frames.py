"""Rigid 2D frames shared by the contact kernels."""

from .._numba import jit


@jit(inline="always")
def rotate(c, s, px, py):
    """(px, py) rotated by the angle with cosine c and sine s."""
    return c * px - s * py, s * px + c * py


@jit(inline="always")
def relative_pose(x1, y1, c1, s1, x2, y2, c2, s2):
    """Body 2 seen from body 1: its centre in body 1's frame (relative to body 1's
    centre, so far-from-origin coordinates cost no precision) and the cosine and sine
    of theta2 - theta1."""
    dx, dy = rotate(c1, -s1, x2 - x1, y2 - y1)
    return dx, dy, c1 * c2 + s1 * s2, c1 * s2 - s1 * c2
