"""Counter-based random numbers: a pure function of (seed, particle id, stream).

A particle's growth rate (and its optional division-angle kick) is drawn from a hash of
the run's seed and the particle's unique id.  No generator state has to travel through
checkpoints, results do not depend on the order in which particles divide, and the
kernels stay free of global random state.  The hash is splitmix64 (Steele et al. 2014).
"""

import numpy as np

from .._numba import jit

STREAM_GROWTH_RATE = 1
STREAM_ANGLE_A = 2
STREAM_ANGLE_B = 3


@jit(inline="always")
def _mix(z):
    z = z + np.uint64(0x9E3779B97F4A7C15)
    z = (z ^ (z >> np.uint64(30))) * np.uint64(0xBF58476D1CE4E5B9)
    z = (z ^ (z >> np.uint64(27))) * np.uint64(0x94D049BB133111EB)
    return z ^ (z >> np.uint64(31))


@jit()
def uniform01(seed, particle_id, stream):
    """Uniform on [0, 1) with 53 random bits."""
    z = _mix(np.uint64(seed))
    z = _mix(z ^ np.uint64(particle_id))
    z = _mix(z ^ np.uint64(stream))
    return np.float64(z >> np.uint64(11)) * (1.0 / 9007199254740992.0)


@jit()
def growth_rate(seed, particle_id, gmin, gmax):
    return gmin + (gmax - gmin) * uniform01(seed, particle_id, STREAM_GROWTH_RATE)


@jit()
def standard_normal(seed, particle_id):
    """Box-Muller from two independent streams."""
    u1 = 1.0 - uniform01(seed, particle_id, STREAM_ANGLE_A)  # (0, 1]
    u2 = uniform01(seed, particle_id, STREAM_ANGLE_B)
    return np.sqrt(-2.0 * np.log(u1)) * np.cos(2.0 * np.pi * u2)
