"""Serial, cached twins of the explicit engine's kernels, for every process that runs on
one thread: each workflow simulation (``threads: 1``, through ``Engine``) and the
analysis jobs, which call the contact search on a few frames.

A parallel kernel, and any kernel that calls one, is never cached (``_numba``: numba
issue #8578), so every such process compiled the engine afresh: about 28 s of CPU per
simulation in session 20 (a whole rod disk run at a_d 2 took 31 s), and 7 of an
overlap-statistics job's 8 s.  A twin (``_numba.serial_twin``) is the same Python
function compiled without ``parallel`` and cached, its calls to parallel kernels going to
their twins; each pair and each particle is computed by the same arithmetic and summed
in the same order, so its results are the parallel kernel's to the bit
(``tests/test_serial_twins.py``; the fingerprints of ``tests/hash_trajectories.py``).

Per step on one thread the ellipses' twins cost what the parallel kernels do, the rods'
about 1.1x (session 20, whole runs side by side, ``tests/bench/serial_engine.py``: rod
disk at a_d 2 0.60x the CPU with the compilation counted, ellipse channel at a_d 2 0.87x,
rod channel at a_d 0.75 1.07x; on dense frames the rod pair kernel 1.06x, the cell list
1.25x; the rods' gap was explained in session 27, below), so over the default grid the rods break about
even and the ellipses save the compilation (docs/default_run_cost.md).

Since session 25 the twin of the pair kernel inlines the pair law, which the parallel
kernel calls (``dynamics.pair_law``, ``_numba.jit(twin_globals=...)``): the same
arithmetic, 1.09-1.14x less CPU for whole default runs of both shapes, 20 s more to
compile once (docs/ellipse_speed.md).

Session 27 explained the rods' gap: an array passed into a call, or into an inlined
function, inside a loop is increfed and decrefed there, two atomic operations per array
and iteration, and the twin paid them where the parallel kernel's loop body (a gufunc of
its own) did not.  The cell list's row pass is written out in its loop
(``neighbours.candidate_pairs``), the rods' pair law takes no scratch arrays
(``shapes.kernels.pair_plain``), and the twin's pair kernel takes its particles as one
chunk (``dynamics.PAIR_CHUNKS``): the same arithmetic in the same order, so the same
results to the bit (docs/ellipse_speed.md, *Session 27*)."""

from .._numba import serial_twin
from . import dynamics as D

advance = serial_twin(D.advance)
snapshot_virial = serial_twin(D.snapshot_virial)
largest_contact = serial_twin(D.largest_contact)
particle_bodies = serial_twin(D.particle_bodies)
pair_forces = serial_twin(D.pair_forces)
candidate_pairs = serial_twin(D.candidate_pairs)
_bodies_kernel = serial_twin(D._bodies_kernel)
_pair_kernel = serial_twin(D._pair_kernel)
