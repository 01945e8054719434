"""The one place the numba kernels branch on the shape: an integer switch over the
registered shapes' kernels (numba cannot call through a table, and a switch keeps
every kernel cacheable).  A new shape adds one branch to each function here."""

from .._numba import jit
from . import ellipse, rod


@jit(inline="always")
def body(shape, length, width, rc):
    """(hx, hy, A, J, r_b) of one particle (see ``Shape``)."""
    if shape == rod.CODE:
        return rod.body(length, width, rc)
    return ellipse.body(length, width, rc)


@jit(inline="always")
def pair(shape, x1, y1, c1, s1, hx1, hy1, x2, y2, c2, s2, hx2, hy2, rc, stiffness, smoothing, roots, entering):
    """(fx, fy, tau1, tau2, cx, cy, measure, kind) of one pair; ``roots``/``entering``
    are scratch (6,)."""
    if shape == rod.CODE:
        return rod.pair(x1, y1, c1, s1, hx1, hy1, x2, y2, c2, s2, hx2, hy2, rc, stiffness, smoothing, roots, entering)
    return ellipse.pair(x1, y1, c1, s1, hx1, hy1, x2, y2, c2, s2, hx2, hy2, rc, stiffness, smoothing, roots, entering)


@jit(inline="always")
def pair_inlined(shape, x1, y1, c1, s1, hx1, hy1, x2, y2, c2, s2, hx2, hy2, rc, stiffness, smoothing, roots, entering):
    """:func:`pair` with the pair law inlined into the caller instead of called: the same
    arithmetic, so the same results to the bit, without a call that passes 17 arguments
    and returns an 8-tuple per candidate pair (whole default runs 1.09-1.14x less CPU,
    docs/run_revisions_inline.json).  For cached callers
    only: the serial twin of the engine's pair kernel (``engine.dynamics._pair_kernel``);
    the parallel kernel, compiled in every process, would compile the whole ellipse
    chain with it (57 s, not 17; docs/ellipse_speed.md, session 19)."""
    if shape == rod.CODE:
        return rod.contact_inlined(x1, y1, c1, s1, hx1, hy1, x2, y2, c2, s2, hx2, hy2, rc, stiffness, smoothing)
    return ellipse.pair_inlined(x1, y1, c1, s1, hx1, hy1, x2, y2, c2, s2, hx2, hy2, rc, stiffness, smoothing, roots,
                                entering)


# A pair kernel hands the scratch arrays only to the laws that use them.  Passing an array
# into a call, or into an inlined function, increfs and decrefs it there (two atomic
# operations each time); per candidate pair that was a quarter of the rods' pair kernel
# (session 27).  The laws of the shapes for which ``pair_needs_scratch`` is False take
# scalars only, through ``pair_plain``.

@jit(inline="always")
def pair_needs_scratch(shape):
    """Whether the shape's pair law uses the scratch arrays (the ellipses' root search)."""
    return shape != rod.CODE


@jit(inline="always")
def pair_plain(shape, x1, y1, c1, s1, hx1, hy1, x2, y2, c2, s2, hx2, hy2, rc, stiffness, smoothing):
    """:func:`pair` of a shape that needs no scratch (``pair_needs_scratch`` False: the rods)."""
    return rod.contact(x1, y1, c1, s1, hx1, hy1, x2, y2, c2, s2, hx2, hy2, rc, stiffness, smoothing)


@jit(inline="always")
def pair_plain_inlined(shape, x1, y1, c1, s1, hx1, hy1, x2, y2, c2, s2, hx2, hy2, rc, stiffness, smoothing):
    """:func:`pair_plain` with the law inlined (as :func:`pair_inlined`)."""
    return rod.contact_inlined(x1, y1, c1, s1, hx1, hy1, x2, y2, c2, s2, hx2, hy2, rc, stiffness, smoothing)


@jit(inline="always")
def wall_side(shape, side, xi, yi, ci, si, hx, hy, rc, stiffness, wall_x):
    """(touching, force magnitude, lever x, lever y, measure) against one flat wall."""
    if shape == rod.CODE:
        return rod.wall_side(side, xi, yi, ci, si, hx, hy, rc, stiffness, wall_x)
    return ellipse.wall_side(side, xi, yi, ci, si, hx, hy, rc, stiffness, wall_x)


@jit(inline="always")
def pair_energy(shape, x1, y1, c1, s1, hx1, hy1, x2, y2, c2, s2, hx2, hy2, rc, stiffness, roots, entering):
    """Contact potential of one pair (``contacts.potentials``)."""
    if shape == rod.CODE:
        return rod.pair_energy(x1, y1, c1, s1, hx1, hy1, x2, y2, c2, s2, hx2, hy2, rc, stiffness, roots, entering)
    return ellipse.pair_energy(x1, y1, c1, s1, hx1, hy1, x2, y2, c2, s2, hx2, hy2, rc, stiffness, roots, entering)


@jit(inline="always")
def wall_energy(shape, side, xi, yi, ci, si, hx, hy, rc, stiffness, wall_x):
    """Contact potential against one flat wall."""
    if shape == rod.CODE:
        return rod.wall_energy(side, xi, yi, ci, si, hx, hy, rc, stiffness, wall_x)
    return ellipse.wall_energy(side, xi, yi, ci, si, hx, hy, rc, stiffness, wall_x)
