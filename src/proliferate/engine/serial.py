"""Serial, cached twins of the engine's parallel kernels and of every kernel that calls
one, for runs on one thread (each workflow simulation, ``threads: 1``) and for the
analysis jobs, which call the contact search on a few frames in a short process.

A parallel kernel, and any kernel that calls one, is never cached (``_numba``: numba
issue #8578), so every process compiled the engine afresh: about 13 of a short
simulation's 15 s and 7 of an overlap-statistics job's 8 s, some 400 s of CPU in the
default reproduction.  A twin is the same Python function compiled without ``parallel``
(``prange`` runs as ``range``), cached, and resolving its callees to their twins (its
globals are a copy of ``dynamics``'s with the twins in place of the parallel kernels).
Each pair and each particle is computed by the same arithmetic and summed in the same
order, so a twin's results are the parallel kernel's to the bit
(``tests/test_serial_twins.py``; the fingerprints of ``tests/hash_trajectories.py``)."""

import types

from .._numba import jit
from . import dynamics as D
from . import neighbours as N


def _twins(module_globals, names, replaced):
    """{name: serial cached twin} of the module's kernels ``names``, whose calls to any
    of ``names`` (and to ``replaced``'s keys) go to twins (and to ``replaced``'s values)."""
    g = dict(module_globals)
    g.update(replaced)
    twins = {}
    for name in names:
        f = module_globals[name].py_func
        copy = types.FunctionType(f.__code__, g, f.__name__, f.__defaults__, f.__closure__)
        copy.__qualname__, copy.__module__, copy.__doc__ = f.__qualname__, f.__module__, f.__doc__
        twins[name] = g[name] = jit()(copy)
    return twins


candidate_pairs = jit()(N.candidate_pairs.py_func)  # its callees are cached serial kernels already
_KERNELS = _twins(vars(D), [
    "_bodies_kernel", "particle_bodies", "_pair_kernel", "pair_forces", "skin_pairs", "compute_forces",
    "forces_of_pairs", "velocities", "velocities_listed", "heun_move", "snapshot_virial", "largest_contact",
    "advance",
], {"candidate_pairs": candidate_pairs})
particle_bodies = _KERNELS["particle_bodies"]
pair_forces = _KERNELS["pair_forces"]
advance = _KERNELS["advance"]
snapshot_virial = _KERNELS["snapshot_virial"]
largest_contact = _KERNELS["largest_contact"]
_pair_kernel = _KERNELS["_pair_kernel"]
_bodies_kernel = _KERNELS["_bodies_kernel"]
