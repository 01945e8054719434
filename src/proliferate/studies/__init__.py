"""Per-run studies and their aggregates.

Each study module (``channel``, ``disk``, ``packing``, ``local_velocity``, ``overlap``) has one
function ``study(traj, ...)`` that takes a :class:`proliferate.io.Trajectory` and
returns an xarray Dataset; reading and writing files is the workflow adapters' job
(``workflow/scripts``).  ``aggregate`` stacks the per-run datasets over the grid.
"""

from . import aggregate, channel, disk, local_velocity, overlap, packing

__all__ = ["aggregate", "channel", "disk", "local_velocity", "overlap", "packing"]
