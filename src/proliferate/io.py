"""Trajectory files: netCDF4, CF conventions, one contiguous ragged array per frame.

Layout: dimension ``frame`` (one per snapshot) and ``obs`` (all particles of all frames
end to end).  ``n_particles(frame)`` carries ``sample_dimension = "obs"``; particle
variables live on ``obs``.  Positions and per-particle quantities are float32 with zlib
and shuffle (trajectories); ``time`` is float64.  Attributes hold the run's config as
sorted JSON and provenance; no wall-clock time, so equal runs give equal bytes.
"""

import dataclasses
import json
import os

import netCDF4
import numpy as np

from .domains import DOMAINS

# Version of the file layout below; a file of another version is refused by name.
TRAJECTORY_FORMAT = "1"
TITLE = "proliferate trajectory"


class TrajectoryError(ValueError):
    """A file that is not a readable, complete trajectory of this layout; the message
    names the file and what is wrong with it."""


# name: (dtype, long_name, units)
PARTICLE_VARIABLES = {
    "id": ("i8", "unique particle id (daughters get fresh ids)", "1"),
    "x": ("f4", "centre x (across the channel); length unit: sqrt of a rod's birth area", "1"),
    "y": ("f4", "centre y (along the channel); length unit: sqrt of a rod's birth area", "1"),
    "theta": ("f4", "angle of the growth axis n = (cos theta, sin theta), unwrapped", "rad"),
    "g": ("f4", "growth progress in [0, 1)", "1"),
    "length": ("f4", "length along the growth axis L = (1 + g) a_d W / 2", "1"),
    "growth_rate": ("f4", "growth rate gamma in units of the mean growth rate", "1"),
    "sxx": ("f4", "contact virial xx: sum_j (c_ij - r_i)_x F_ij,x (friction zeta = 1 per area)", "1"),
    "syy": ("f4", "contact virial yy", "1"),
    "sxy": ("f4", "contact virial xy, symmetrised", "1"),
}


def ragged_to_frames(counts, arrays):
    """Split contiguous ragged arrays into one dict of arrays per frame."""
    counts = np.asarray(counts, dtype=np.int64)
    edges = np.concatenate([[0], np.cumsum(counts)])
    total = int(edges[-1])
    for name, a in arrays.items():
        if len(a) != total:
            raise ValueError(f"ragged variable {name!r} has {len(a)} entries, counts sum to {total}")
    return [{name: a[edges[k]:edges[k + 1]] for name, a in arrays.items()} for k in range(len(counts))]


@dataclasses.dataclass
class Trajectory:
    """A run read back: per-frame arrays plus the file's metadata."""

    time: np.ndarray
    n_particles: np.ndarray
    frames: list
    attrs: dict
    frame_variables: dict
    source: str = "a trajectory"  # the file it was read from, for messages

    @property
    def config(self):
        return json.loads(self.attrs["config"])

    @property
    def complete(self):
        return self.attrs.get("complete") == "true"

    @property
    def scene(self):
        """What drawing a frame needs besides the particles: shape, a_d, seed, geometry,
        particle width and corner radius, and every domain key (as numbers, so that the
        scenes of all runs have the same fields)."""
        cfg = self.config
        return {"shape": cfg["shape"], "a_d": float(cfg["aspect"]), "seed": int(cfg["seed"]),
                "geometry": cfg["geometry"], "width": float(self.attrs["width"]),
                "corner_radius": float(self.attrs["corner_radius"]),
                **{k: float(cfg[k]) for d in DOMAINS.values() for k in d.parameters}}

    def __len__(self):
        return len(self.frames)


def write_trajectory(path, time, counts, particles, frame_variables=None, attrs=None):
    """Write a trajectory atomically (temporary file, then rename)."""
    tmp = f"{path}.tmp"
    counts = np.asarray(counts, dtype=np.int32)
    with netCDF4.Dataset(tmp, "w", format="NETCDF4") as ds:
        ds.createDimension("frame", len(counts))
        ds.createDimension("obs", int(counts.sum()))
        v = ds.createVariable("time", "f8", ("frame",))
        v.long_name = "simulated time"
        v.units = "1"
        v.comment = "in units of the mean growth time 1/<gamma>"
        v[:] = np.asarray(time, dtype=np.float64)
        v = ds.createVariable("n_particles", "i4", ("frame",))
        v.long_name = "number of particles in the frame"
        v.sample_dimension = "obs"
        v.units = "1"
        v[:] = counts
        for name, (dtype, long_name, units) in PARTICLE_VARIABLES.items():
            var = ds.createVariable(name, dtype, ("obs",), zlib=True, shuffle=True, complevel=4)
            var.long_name = long_name
            var.units = units
            var[:] = np.asarray(particles[name]).astype(dtype)
        for name, (values, long_name, units) in (frame_variables or {}).items():
            var = ds.createVariable(name, "f8", ("frame",))
            var.long_name = long_name
            var.units = units
            var[:] = np.asarray(values, dtype=np.float64)
        ds.title = TITLE
        ds.Conventions = "CF-1.8"
        ds.featureType = "trajectory"
        ds.trajectory_format = TRAJECTORY_FORMAT
        for key, value in sorted((attrs or {}).items()):
            ds.setncattr(key, _attr(value))
    os.replace(tmp, path)


def _attr(value):
    if isinstance(value, bool) or value is None:
        return str(value).lower()
    if isinstance(value, (dict, list, tuple)):
        return json.dumps(value, sort_keys=True)
    return value


def read_trajectory(path, require_complete=False):
    """Read a trajectory written by the engine; returns a :class:`Trajectory`.

    Raises :class:`TrajectoryError` naming the file when it is missing, damaged, not a
    netCDF file, not a proliferate trajectory, of another layout version, or (with
    ``require_complete``) the file of a run that stopped early or never finished.
    """
    if not os.path.exists(path):
        raise TrajectoryError(f"trajectory {path}: no such file")
    try:
        ds = netCDF4.Dataset(path)
    except OSError as err:
        raise TrajectoryError(f"trajectory {path}: not a readable netCDF file ({err}); "
                              "it may be damaged or truncated: run its simulation again") from None
    with ds:
        attrs = {k: ds.getncattr(k) for k in ds.ncattrs()}
        if attrs.get("title") != TITLE or "n_particles" not in ds.variables:
            raise TrajectoryError(f"trajectory {path}: a netCDF file, but not a proliferate trajectory "
                                  f"(title {attrs.get('title', '')!r})")
        version = str(attrs.get("trajectory_format", TRAJECTORY_FORMAT))  # files before the attribute: 1
        if version != TRAJECTORY_FORMAT:
            raise TrajectoryError(f"trajectory {path}: layout version {version}, this proliferate reads "
                                  f"version {TRAJECTORY_FORMAT}; rerun its simulation with this version")
        try:
            counts = ds["n_particles"][:].filled().astype(np.int64)
            arrays = {name: ds[name][:].filled() for name in PARTICLE_VARIABLES if name in ds.variables}
            time = ds["time"][:].filled()
            frame_vars = {
                name: ds[name][:].filled()
                for name, var in ds.variables.items()
                if var.dimensions == ("frame",) and name not in ("time", "n_particles")
            }
        except (OSError, RuntimeError, IndexError, KeyError) as err:
            raise TrajectoryError(f"trajectory {path}: damaged ({err}); run its simulation again") from None
    try:
        frames = ragged_to_frames(counts, arrays)
    except ValueError as err:
        raise TrajectoryError(f"trajectory {path}: {err}") from None
    traj = Trajectory(time, counts, frames, attrs, frame_vars, str(path))
    if require_complete:
        check_complete(traj)
    return traj


def check_complete(traj):
    """Raise TrajectoryError naming the run if it stopped early or never finished (its
    statistics would be silently wrong)."""
    if not traj.complete:
        why = traj.attrs.get("error") or "it did not finish"
        raise TrajectoryError(f"trajectory {traj.source} is incomplete (complete = {traj.attrs.get('complete')!r}: "
                              f"{why}); its statistics would be silently wrong: fix the run and simulate it again")


def write_dataset(ds, path):
    """Write a statistics dataset (xarray) reproducibly and atomically.

    Variables, coordinates and attributes go in sorted order: xarray's own order can
    follow set iteration, which differs between processes, and so would the bytes of
    equal results.  Written to a temporary file, then renamed, so a killed job never
    leaves a partial file under the final name.
    """
    import xarray as xr

    ordered = xr.Dataset(
        {k: ds[k].variable for k in sorted(ds.data_vars)},
        coords={k: ds.coords[k].variable for k in sorted(ds.coords)},
        attrs=dict(sorted(ds.attrs.items())),
    )
    tmp = f"{path}.tmp"
    ordered.to_netcdf(tmp)
    os.replace(tmp, path)
