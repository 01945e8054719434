"""Run a simulation from a config: snapshots, checkpoints, progress, clear failures.

Files of a run writing ``OUT.nc``:

* ``OUT.nc.parts/segment_NNNNN.npz``: frames written since the previous checkpoint,
* ``OUT.nc.parts/checkpoint.npz``: the full state after the last segment,
* ``OUT.nc``: assembled at the end (or when the run stops on an error, then with the
  attribute ``complete = "false"`` and the error message), after which the parts go.

Killed at any moment, the same command resumes from the last checkpoint; since the
dynamics are deterministic (counter-based randomness, thread-independent sums) the
final file is byte-identical to that of an uninterrupted run.
"""

import glob
import hashlib
import logging
import os
import shutil
import subprocess
import time

import numba
import numpy as np

from .. import __version__
from ..config import physics_json, validate
from ..domains import period_x
from ..io import PARTICLE_VARIABLES, write_trajectory
from ..shapes import ROD, SHAPES, bounding_radius, interaction_range, particle_length, run_geometry
from . import dynamics as D
from .rng import growth_rate

log = logging.getLogger("proliferate")


class SimulationError(RuntimeError):
    """The run cannot continue; the message says when, where, why and what to change."""


def model_arrays(cfg):
    """Integer and float parameter arrays of the numba kernels, and the cell grid."""
    a_d = cfg["aspect"]
    shape = SHAPES[cfg["shape"]]
    W, rc = run_geometry(shape, a_d)
    cutoff = interaction_range(shape, a_d)
    fp = np.zeros(D.N_FLOAT)
    ip = np.zeros(D.N_INT, dtype=np.int64)
    fp[D.F_ASPECT] = a_d
    fp[D.F_WIDTH] = W
    fp[D.F_RC] = rc
    fp[D.F_STIFF] = cfg["rod_stiffness"] if shape == ROD else cfg["ellipse_stiffness"]
    fp[D.F_FRICTION] = cfg["friction"]
    fp[D.F_DXMAX] = cfg["dx_max"]
    fp[D.F_DTMIN] = cfg["dt_min"]
    fp[D.F_DTMAX] = cfg["dt_max"]
    fp[D.F_DTFIXED] = cfg["dt_fixed"]
    fp[D.F_GMIN] = cfg["growth_rate_min"]
    fp[D.F_GMAX] = cfg["growth_rate_max"]
    fp[D.F_NOISE] = cfg["division_angle_noise"]
    fp[D.F_MAXMEASURE] = (cfg["max_overlap"] if shape == ROD else cfg["max_chord"]) * W
    ip[D.I_SHAPE] = shape
    ip[D.I_ADAPTIVE] = cfg["step_control"] == "adaptive"
    ip[D.I_HEUN] = cfg["integrator"] == "heun"
    ip[D.I_SEED] = cfg["seed"]
    ip[D.I_MAXN] = cfg["max_particles"]
    ip[D.I_CENTROID] = cfg["rod_contact_point"] == "load_centroid"
    if cfg["geometry"] == "channel":
        ip[D.I_GEOMETRY] = D.GEOM_CHANNEL
        width, length = cfg["channel_width"], cfg["channel_length"]
        nx = int(np.floor(width / cutoff))  # >= 3 (config.validate)
        fp[D.F_CELL] = width / nx
        fp[D.F_X0] = -0.5 * width
        fp[D.F_Y0] = -0.5 * length - cutoff
        ip[D.I_NX] = nx
        ip[D.I_NY] = int(np.ceil((length + 2 * cutoff) / fp[D.F_CELL]))
        fp[D.F_HALFLEN] = 0.5 * length
        period = period_x(cfg)
        if period is None:
            fp[D.F_WALLX] = 0.5 * width
        fp[D.F_PERIOD] = period or 0.0
    else:
        ip[D.I_GEOMETRY] = D.GEOM_DISK
        R = cfg["disk_radius"]
        fp[D.F_RADIUS] = R
        fp[D.F_CELL] = cutoff
        fp[D.F_X0] = fp[D.F_Y0] = -R - cutoff
        ip[D.I_NX] = ip[D.I_NY] = int(np.ceil((2 * R + 2 * cutoff) / cutoff))
    return ip, fp


class State:
    """Structure of arrays with spare capacity; ``n`` live particles."""

    FIELDS = ("x", "y", "theta", "g", "gamma", "ids")

    def __init__(self, n, capacity):
        self.n = n
        self.x = np.zeros(capacity)
        self.y = np.zeros(capacity)
        self.theta = np.zeros(capacity)
        self.g = np.zeros(capacity)
        self.gamma = np.zeros(capacity)
        self.ids = np.zeros(capacity, dtype=np.int64)
        self.next_id = 0
        self.t = 0.0

    def grow(self, capacity):
        for f in self.FIELDS:
            old = getattr(self, f)
            new = np.zeros(capacity, dtype=old.dtype)
            new[: self.n] = old[: self.n]
            setattr(self, f, new)

    def live(self, field):
        return getattr(self, field)[: self.n]

    def copy(self):
        out = State(self.n, self.x.shape[0])
        for f in self.FIELDS:
            getattr(out, f)[:] = getattr(self, f)
        out.next_id, out.t = self.next_id, self.t
        return out


def initial_state(cfg):
    """``n_initial`` randomly oriented particles near the centre, bounding circles apart."""
    rng = np.random.default_rng([cfg["seed"], 12345])
    a_d = cfg["aspect"]
    shape = SHAPES[cfg["shape"]]
    W, rc = run_geometry(shape, a_d)
    n0 = cfg["n_initial"]
    st = State(n0, max(64, 4 * n0))
    placed = 0
    tries = 0
    radius = cfg["seed_radius"]  # inside the domain (config.validate)
    while placed < n0:
        tries += 1
        if tries > 100_000:
            raise SimulationError(
                f"could not place {n0} non-overlapping particles within seed_radius = {cfg['seed_radius']}; "
                "raise config key 'seed_radius' or lower 'n_initial'"
            )
        r = radius * np.sqrt(rng.uniform())
        phi = rng.uniform(0, 2 * np.pi)
        x, y = r * np.cos(phi), r * np.sin(phi)
        g = rng.uniform(0.0, 1.0)
        rb = bounding_radius(shape, particle_length(g, a_d, W), W, rc)
        ok = True
        for k in range(placed):
            rbk = bounding_radius(shape, particle_length(st.g[k], a_d, W), W, rc)
            if np.hypot(x - st.x[k], y - st.y[k]) < rb + rbk:
                ok = False
                break
        if not ok:
            continue
        st.x[placed], st.y[placed] = x, y
        st.theta[placed] = rng.uniform(0, 2 * np.pi)
        st.g[placed] = g
        st.ids[placed] = placed
        st.gamma[placed] = growth_rate(cfg["seed"], placed, cfg["growth_rate_min"], cfg["growth_rate_max"])
        placed += 1
    st.next_id = n0
    return st


def _git_commit():
    here = os.path.dirname(os.path.abspath(__file__))
    try:
        out = subprocess.run(["git", "-C", here, "rev-parse", "HEAD"], capture_output=True, text=True, timeout=5)
        return out.stdout.strip() or "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"


class Run:
    """One simulation writing one trajectory file; ``run()`` does everything."""

    def __init__(self, cfg, out):
        self.cfg = validate(cfg)
        self.out = out
        self.parts = out + ".parts"
        self.ip, self.fp = model_arrays(self.cfg)
        self.physics = physics_json(self.cfg)
        self.physics_hash = hashlib.sha256(self.physics.encode()).hexdigest()
        interval = self.cfg["snapshot_interval"]
        self.n_frames = int(np.floor(self.cfg["t_end"] / interval + 1e-9)) + 1
        self.counters = np.zeros(D.N_COUNTERS, dtype=np.int64)
        self._buffer = []  # frames not yet in a segment

    # ------------------------------------------------------------------ frames
    def _frame(self, st, k):
        n = st.n
        sxx, syy, sxy = D.snapshot_virial(n, self.ip, self.fp, st.x, st.y, st.theta, st.g)
        a_d = self.fp[D.F_ASPECT]
        W = self.fp[D.F_WIDTH]
        return {
            "time": k * self.cfg["snapshot_interval"],
            "steps": int(self.counters[D.C_STEPS]),
            "id": st.live("ids").copy(),
            "x": st.live("x").copy(),
            "y": st.live("y").copy(),
            "theta": st.live("theta").copy(),
            "g": st.live("g").copy(),
            "length": particle_length(st.live("g"), a_d, W),
            "growth_rate": st.live("gamma").copy(),
            "sxx": sxx,
            "syy": syy,
            "sxy": sxy,
        }

    # ------------------------------------------------------------- persistence
    def _segments(self):
        return sorted(glob.glob(os.path.join(self.parts, "segment_*.npz")))

    def _flush_segment(self):
        if not self._buffer:
            return
        os.makedirs(self.parts, exist_ok=True)
        k = len(self._segments())
        data = _stack_frames(self._buffer)
        _atomic_savez(os.path.join(self.parts, f"segment_{k:05d}.npz"), data)
        self._buffer = []

    def _checkpoint(self, st, k):
        self._flush_segment()
        data = {f: st.live(f) for f in State.FIELDS}
        data.update(
            t=np.float64(st.t), next_id=np.int64(st.next_id), frame=np.int64(k),
            counters=self.counters, n_segments=np.int64(len(self._segments())),
            physics_hash=np.array(self.physics_hash),
        )
        _atomic_savez(os.path.join(self.parts, "checkpoint.npz"), data)

    def _resume(self):
        path = os.path.join(self.parts, "checkpoint.npz")
        if not os.path.exists(path):
            return None
        with np.load(path) as ck:
            if str(ck["physics_hash"]) != self.physics_hash:
                raise SimulationError(
                    f"the checkpoint in {self.parts} belongs to a run with a different configuration; "
                    "remove that folder or pass --restart to start over"
                )
            n = len(ck["x"])
            st = State(n, max(64, 4 * n))
            for f in State.FIELDS:
                getattr(st, f)[:n] = ck[f]
            st.t = float(ck["t"])
            st.next_id = int(ck["next_id"])
            self.counters[:] = ck["counters"]
            k = int(ck["frame"])
            n_seg = int(ck["n_segments"])
        for extra in self._segments()[n_seg:]:  # written after the checkpoint: redo them
            os.remove(extra)
        log.info("resuming %s from checkpoint at t = %.4g (frame %d, %d particles)", self.out, st.t, k, n)
        return st, k

    def _assemble(self, complete, error=""):
        frames = []
        for seg in self._segments():
            with np.load(seg) as z:
                frames.append({key: z[key] for key in z.files})
        if self._buffer:
            frames.append(_stack_frames(self._buffer))
        data = {key: np.concatenate([f[key] for f in frames]) for key in frames[0]}
        attrs = {
            "config": self.physics,
            "proliferate_version": __version__,
            "git_commit": _git_commit(),
            "numpy_version": np.__version__,
            "numba_version": numba.__version__,
            "complete": "true" if complete else "false",
            "error": error,
            "shape": self.cfg["shape"],
            "geometry": self.cfg["geometry"],
            "aspect": self.cfg["aspect"],
            "width": float(self.fp[D.F_WIDTH]),
            "corner_radius": float(self.fp[D.F_RC]),
        }
        for name, idx in (("n_steps", D.C_STEPS), ("n_contacts", D.C_CONTACTS),
                          ("n_frame_penetrations", D.C_FRAME_PENETRATIONS), ("n_contained", D.C_CONTAINED),
                          ("n_crossing4", D.C_CROSSING4), ("n_wall_contacts", D.C_WALL_CONTACTS),
                          ("n_divisions", D.C_DIVISIONS), ("n_removed", D.C_REMOVED)):
            attrs[name] = np.int64(self.counters[idx])
        particles = {name: data[name] for name in PARTICLE_VARIABLES}
        frame_vars = {"steps": (data["steps"], "cumulative number of time steps", "1")}
        write_trajectory(self.out, data["time"], data["counts"], particles, frame_vars, attrs)
        shutil.rmtree(self.parts, ignore_errors=True)

    # ---------------------------------------------------------------- running
    def run(self, restart=False):
        cfg = self.cfg
        threads = cfg["threads"] or numba.config.NUMBA_NUM_THREADS
        numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))
        if restart:
            shutil.rmtree(self.parts, ignore_errors=True)
            if os.path.exists(self.out):
                os.remove(self.out)
        if os.path.exists(self.out) and not os.path.exists(self.parts):
            from ..io import TrajectoryError, read_trajectory

            try:
                existing = read_trajectory(self.out)
            except TrajectoryError as err:  # never overwrite what the user did not ask to
                raise TrajectoryError(f"{err}; pass --restart to replace it or choose another --out") from None
            if existing.attrs.get("config") != self.physics:
                raise SimulationError(
                    f"{self.out} exists and was made with a different configuration; "
                    "pass --restart to replace it or choose another --out"
                )
            if not existing.complete:
                log.warning("%s exists but is incomplete (%s); pass --restart to run again",
                            self.out, existing.attrs.get("error", ""))
            else:
                log.info("%s exists; nothing to do (pass --restart to run again)", self.out)
            return self.out
        resumed = self._resume()
        if resumed is None:
            shutil.rmtree(self.parts, ignore_errors=True)
            st, k = initial_state(cfg), 0
            self._buffer.append(self._frame(st, 0))
        else:
            st, k = resumed
        interval = cfg["snapshot_interval"]
        wall0 = time.monotonic()
        last_progress = last_ckpt = wall0
        sim0, steps0 = st.t, self.counters[D.C_STEPS]
        work0 = 0.0
        while k < self.n_frames - 1:
            status, ii, jj, val, work = self.advance_state(st, (k + 1) * interval)
            work0 += work
            if status != D.OK:
                msg = self.error_message(status, st, ii, jj, val)
                log.error(msg)
                self._assemble(complete=False, error=msg)
                raise SimulationError(msg)
            k += 1
            self._buffer.append(self._frame(st, k))
            now = time.monotonic()
            if now - last_progress >= cfg["progress_interval"] or k == self.n_frames - 1:
                self._progress(st, k, now - wall0, st.t - sim0, self.counters[D.C_STEPS] - steps0, work0)
                last_progress = now
            if now - last_ckpt >= cfg["checkpoint_interval"] and k < self.n_frames - 1:
                self._checkpoint(st, k)
                last_ckpt = time.monotonic()
        self._assemble(complete=True)
        return self.out

    def advance_state(self, st, t_target):
        """Advance ``st`` in place to ``t_target`` (growing its capacity as needed) or
        until the engine stops; returns ``(status, i, j, value, particle_steps)``."""
        work = 0.0
        while True:
            n_before, steps_before = st.n, self.counters[D.C_STEPS]
            status, n, next_id, t, i, j, val = D.advance(
                st.n, st.x, st.y, st.theta, st.g, st.gamma, st.ids, st.next_id, st.t,
                t_target, self.ip, self.fp, self.counters,
            )
            st.n, st.next_id, st.t = n, next_id, t
            work += 0.5 * (n_before + n) * (self.counters[D.C_STEPS] - steps_before)
            if status != D.NEED_CAPACITY:
                return status, i, j, val, work
            st.grow(4 * st.n + 64)

    def _progress(self, st, k, wall, sim, steps, work):
        rate = sim / wall if wall > 0 else 0.0
        left = (self.cfg["t_end"] - st.t) / rate if rate > 0 else float("nan")
        log.info(
            "t = %.3f / %.3f  N = %d  frame %d/%d  %.0f steps/s  %.3g particle-steps/s  "
            "~%s left at the current rate",
            st.t, self.cfg["t_end"], st.n, k, self.n_frames - 1, steps / max(wall, 1e-9),
            work / max(wall, 1e-9), _hms(left),
        )

    def error_message(self, status, st, i, j, val):
        """What stopped the engine, where, and the config key to change."""
        where = f"at t = {st.t:.6g} (step {int(self.counters[D.C_STEPS])})"
        pid = lambda k: int(st.ids[k]) if 0 <= k < st.n else -1
        if status == D.ERR_NONFINITE:
            return (f"non-finite position or velocity {where} for particle id {pid(i)}: the dynamics blew up; "
                    "lower dx_max or dt_max (or dt_fixed), or check the stiffness")
        if status == D.ERR_OVERLAP:
            key = "max_overlap" if self.ip[D.I_SHAPE] == ROD else "max_chord"
            other = f"particle id {pid(j)}" if j >= 0 else "the wall"
            return (f"overlap {val / self.fp[D.F_WIDTH]:.3g} W between particle id {pid(i)} and {other} {where} "
                    f"exceeds {key} = {self.cfg[key]}: the contacts are too soft for the pressure or the step "
                    "too large; raise the stiffness (rod_stiffness / ellipse_stiffness) or lower dx_max / dt_max")
        if status == D.ERR_STEP:
            return (f"the adaptive step needs dt = {val:.3g} < dt_min = {self.cfg['dt_min']} {where} "
                    f"(fastest particle id {pid(i)}): the system is too stiff or blowing up; "
                    "lower dt_min or the stiffness, or check the configuration")
        if status == D.ERR_COUNT:
            return (f"{int(val)} particles {where} exceed max_particles = {self.cfg['max_particles']}; "
                    "raise max_particles or shrink the domain")
        return f"unknown engine status {status} {where}"


def _hms(seconds):
    if not np.isfinite(seconds):
        return "?"
    s = int(seconds)
    return f"{s // 3600:d}:{s % 3600 // 60:02d}:{s % 60:02d}"


def _stack_frames(frames):
    out = {"time": np.array([f["time"] for f in frames]),
           "steps": np.array([f["steps"] for f in frames], dtype=np.int64),
           "counts": np.array([len(f["x"]) for f in frames], dtype=np.int64)}
    for name in PARTICLE_VARIABLES:
        out[name] = np.concatenate([f[name] for f in frames])
    return out


def _atomic_savez(path, data):
    tmp = path + ".tmp.npz"
    np.savez(tmp, **data)
    os.replace(tmp, path)


def simulate(cfg, out, restart=False):
    """Run one simulation to ``out`` (netCDF); returns the path."""
    return Run(cfg, out).run(restart=restart)
