"""Serial, cached twins of the engine's parallel kernels, for code that calls them on a
few frames in a short process: the analysis jobs of the workflow.

A parallel kernel is never cached (``_numba``: numba issue #8578), so every such process
compiled the engine's afresh: about 7 of an overlap-statistics job's 8 s, some 200 s of
CPU in the default reproduction.  A twin is the same Python function compiled without
``parallel`` (``prange`` runs as ``range``) and cached; each pair and each particle is
computed by the same arithmetic, so its results are the parallel kernel's to the bit
(``tests/test_serial_twins.py``).

Why the simulations do not run on them (measured in session 19, one thread, a dense
frame of each shape): the serial twins are slower per call than the parallel kernels on
one thread (a rod velocity evaluation 181 against 130 us, the cell list 58 against 30,
an ellipse one 735 against 676), which over a whole run costs more than the 13 s of
compilation they save; for a few frames the compilation is all that counts."""

from .._numba import serial_twin
from . import dynamics as D
from . import neighbours as N

candidate_pairs = serial_twin(N.candidate_pairs)
_bodies_kernel = serial_twin(D._bodies_kernel)
_pair_kernel = serial_twin(D._pair_kernel)


def particle_bodies(n, m, g, th, w):
    """``dynamics.particle_bodies``, serial."""
    _bodies_kernel(n, m.shape, m.a_d, m.width, m.rc, m.friction, g, th,
                   w.L, w.c, w.s, w.hx, w.hy, w.rb, w.mut, w.mur)


def pair_forces(n, m, x, y, w, first, pj, pdx, listed=False):
    """``dynamics.pair_forces``, serial."""
    return _pair_kernel(n, m.shape, m.rc, m.stiffness, m.smoothing, x, y, w.c, w.s, w.hx, w.hy, first, pj, pdx,
                        listed, w.rb, m.period)
