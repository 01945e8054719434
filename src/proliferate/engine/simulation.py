"""Run a simulation from a config: snapshots, checkpoints, progress, clear failures.

Files of a run writing ``OUT.nc``:

* ``OUT.nc.parts/segment_NNNNN.npz``: frames written since the previous checkpoint,
* ``OUT.nc.parts/checkpoint.npz``: the full state after the last segment,
* ``OUT.nc``: assembled at the end (or when the run stops on an error, then with the
  attribute ``complete = "false"`` and the error message), after which the parts go.

Killed at any moment, the same command resumes from the last checkpoint; since the
dynamics are deterministic (counter-based randomness, thread-independent sums) the
final file is byte-identical to that of an uninterrupted run.  Stopped by SIGTERM (a
batch system's time limit) or SIGINT (Ctrl-C), a run writes a checkpoint at the next
frame and exits (``RunInterrupted``), so nothing since the last checkpoint is lost; a
second signal acts at once.
"""

import glob
import hashlib
import logging
import os
import shutil
import signal
import subprocess
import time

import numba
import numpy as np

from .. import __version__
from .._numba import thread_count
from ..config import physics_json
from ..io import PARTICLE_VARIABLES, write_trajectory
from ..shapes import particle_length
from . import dynamics as D
from .model import C_STEPS, COUNTERS
from .engine import Engine, SimulationError, State, initial_state

log = logging.getLogger("proliferate")

STOP_SIGNALS = (signal.SIGTERM, signal.SIGINT)


class RunInterrupted(SimulationError):
    """Stopped by a signal; a checkpoint was written, the same command resumes."""

    def __init__(self, message, signum):
        super().__init__(message)
        self.signum = signum


class _StopOnSignal:
    """While active, SIGTERM and SIGINT only set ``received``: the run stops at the next
    frame, where its state can be checkpointed whole.  The first signal puts the previous
    handler back, so a second one acts at once.  Outside the main thread (where Python
    cannot take signals) it does nothing."""

    def __init__(self):
        self.received = None
        self._previous = {}

    def _handle(self, signum, _frame):
        self.received = signum
        signal.signal(signum, self._previous.get(signum, signal.SIG_DFL))

    def __enter__(self):
        try:
            for sig in STOP_SIGNALS:
                self._previous[sig] = signal.signal(sig, self._handle)
        except ValueError:  # not the main thread
            self._previous.clear()
        return self

    def __exit__(self, *exc):
        for sig, handler in self._previous.items():
            signal.signal(sig, handler)
        return False


def _git_commit():
    here = os.path.dirname(os.path.abspath(__file__))
    try:
        out = subprocess.run(["git", "-C", here, "rev-parse", "HEAD"], capture_output=True, text=True, timeout=5)
        return out.stdout.strip() or "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"


class Run:
    """One simulation writing one trajectory file; ``run()`` does everything.  The
    stepping is the :class:`~proliferate.engine.engine.Engine`'s; this class drives it
    frame by frame and persists what it produces (segments, checkpoints, the file)."""

    def __init__(self, cfg, out):
        self.engine = Engine(cfg)
        self.cfg = self.engine.cfg
        self.counters = self.engine.counters
        self.out = out
        self.parts = out + ".parts"
        self.physics = physics_json(self.cfg)
        self.physics_hash = hashlib.sha256(self.physics.encode()).hexdigest()
        interval = self.cfg["snapshot_interval"]
        self.n_frames = int(np.floor(self.cfg["t_end"] / interval + 1e-9)) + 1
        self._buffer = []  # frames not yet in a segment

    # ------------------------------------------------------------------ frames
    def _frame(self, st, k):
        sxx, syy, sxy = self.engine.virial(st)
        return {
            "time": k * self.cfg["snapshot_interval"],
            "steps": int(self.counters[C_STEPS]),
            "id": st.live("ids").copy(),
            "x": st.live("x").copy(),
            "y": st.live("y").copy(),
            "theta": st.live("theta").copy(),
            "g": st.live("g").copy(),
            "length": particle_length(st.live("g"), self.cfg["aspect"], self.engine.width),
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
            t=np.float64(st.t), next_id=np.int64(st.next_id), frame=np.int64(k), dt_next=np.float64(st.dt_next),
            counters=self.counters, n_segments=np.int64(len(self._segments())),
            physics_hash=np.array(self.physics_hash),
        )
        _atomic_savez(os.path.join(self.parts, "checkpoint.npz"), data)

    def _load_checkpoint(self, remedy):
        """The checkpoint's arrays, or None if there is none.  One that belongs to another
        configuration (physics hash) is refused, with ``remedy`` saying what to do."""
        path = os.path.join(self.parts, "checkpoint.npz")
        if not os.path.exists(path):
            return None
        with np.load(path) as ck:
            if str(ck["physics_hash"]) != self.physics_hash:
                raise SimulationError(
                    f"the checkpoint in {self.parts} belongs to a run with a different configuration; {remedy}")
            return {key: ck[key] for key in ck.files}

    def _resume(self):
        ck = self._load_checkpoint("remove that folder or pass --restart to start over")
        if ck is None:
            return None
        n = len(ck["x"])
        st = State(n, max(64, 4 * n))
        for f in State.FIELDS:
            getattr(st, f)[:n] = ck[f]
        st.t = float(ck["t"])
        st.next_id = int(ck["next_id"])
        st.dt_next = float(ck["dt_next"]) if "dt_next" in ck else 0.0
        self.counters[:] = ck["counters"]
        k = int(ck["frame"])
        n_seg = int(ck["n_segments"])
        for extra in self._segments()[n_seg:]:  # written after the checkpoint: redo them
            os.remove(extra)
        log.info("resuming %s from checkpoint at t = %.4g (frame %d, %d particles)", self.out, st.t, k, n)
        return st, k

    def _assemble(self, complete, error=""):
        frames = self._segment_frames(self._segments())
        if self._buffer:
            frames.append(_stack_frames(self._buffer))
        self._write(self.out, frames, complete, error, self.counters)
        shutil.rmtree(self.parts, ignore_errors=True)

    @staticmethod
    def _segment_frames(paths):
        frames = []
        for seg in paths:
            with np.load(seg) as z:
                frames.append({key: z[key] for key in z.files})
        return frames

    def write_partial(self, dest):
        """Write the frames this run has checkpointed so far to ``dest`` as a trajectory
        marked ``complete = "false"``, leaving the run's own files alone (it may be running
        or stopped; segments written after its checkpoint are left out, since a resume
        redoes them).  Returns the number of frames, 0 (and no file) if there are none."""
        # another run's checkpoint would make a file that names a config it was not run with
        ck = self._load_checkpoint("pass the run's own config and --set values")
        if ck is None:
            return 0
        n_seg, t, counters = int(ck["n_segments"]), float(ck["t"]), ck["counters"]  # the event counts at the checkpoint
        frames = self._segment_frames(self._segments()[:n_seg])
        if not frames:
            return 0
        self._write(dest, frames, False, f"partial: the frames checkpointed by t = {t:g} of a run still to finish",
                    counters)
        return sum(len(f["time"]) for f in frames)

    def _write(self, dest, frames, complete, error, counters):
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
            "width": self.engine.width,
            "corner_radius": self.engine.corner_radius,
            "contact_stiffness": float(self.engine.model.stiffness),  # after stiffness_scaling
        }
        for idx, name in enumerate(COUNTERS):
            attrs[name] = np.int64(counters[idx])
        particles = {name: data[name] for name in PARTICLE_VARIABLES}
        frame_vars = {"steps": (data["steps"], "cumulative number of time steps", "1")}
        write_trajectory(dest, data["time"], data["counts"], particles, frame_vars, attrs)

    # ---------------------------------------------------------------- running
    def run(self, restart=False):
        cfg = self.cfg
        numba.set_num_threads(thread_count(cfg["threads"]))  # for the frames' work too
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
        sim0, steps0 = st.t, self.counters[C_STEPS]
        work0 = 0.0
        with _StopOnSignal() as stop:
            while k < self.n_frames - 1:
                status, ii, jj, val, work = self.engine.advance(st, (k + 1) * interval)
                work0 += work
                if status != D.OK:
                    msg = self.engine.error_message(status, st, ii, jj, val)
                    log.error(msg)
                    self._assemble(complete=False, error=msg)
                    raise SimulationError(msg)
                k += 1
                self._buffer.append(self._frame(st, k))
                now = time.monotonic()
                if now - last_progress >= cfg["progress_interval"] or k == self.n_frames - 1:
                    self._progress(st, k, now - wall0, st.t - sim0, self.counters[C_STEPS] - steps0, work0)
                    last_progress = now
                if stop.received is not None and k < self.n_frames - 1:
                    self._checkpoint(st, k)
                    name = signal.Signals(stop.received).name
                    msg = (f"interrupted by {name} at t = {st.t:.4g} (frame {k}/{self.n_frames - 1}); "
                           f"checkpoint written to {self.parts}: the same command resumes")
                    log.warning(msg)
                    raise RunInterrupted(msg, stop.received)
                if now - last_ckpt >= cfg["checkpoint_interval"] and k < self.n_frames - 1:
                    self._checkpoint(st, k)
                    last_ckpt = time.monotonic()
        self._assemble(complete=True)
        return self.out

    def _progress(self, st, k, wall, sim, steps, work):
        rate = sim / wall if wall > 0 else 0.0
        left = (self.cfg["t_end"] - st.t) / rate if rate > 0 else float("nan")
        log.info(
            "t = %.3f / %.3f  N = %d  frame %d/%d  %.0f steps/s  %.3g particle-steps/s  "
            "~%s left at the current rate",
            st.t, self.cfg["t_end"], st.n, k, self.n_frames - 1, steps / max(wall, 1e-9),
            work / max(wall, 1e-9), _hms(left),
        )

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
