"""The engine: a run's model as the numba kernels take it, the particle state, and
stepping that state; nothing here touches a file (``simulation.Run`` persists).

``Engine(cfg)`` holds the kernels' records (``model.Model``, ``model.Grid``) and the
run's event counters;
``engine.advance(state, t)`` steps a :class:`State` in place until ``t`` or until the
dynamics stop it, and ``engine.error_message`` says what stopped it and which key to
change.  ``initial_state(cfg)`` places the founders.
"""

import numpy as np

from .._numba import numba_threads, thread_count
from ..config import validate
from ..shapes import particle_length
from ..shapes import shape as shape_of
from . import dynamics as D
from . import serial
from .chebyshev import ChebyshevStepper
from .implicit import ImplicitStepper, LinearImplicitStepper
from .model import C_STEPS, IMPLICIT, LINEAR_IMPLICIT, N_COUNTERS, RKC, Particles, build
from .rng import growth_rate


class SimulationError(RuntimeError):
    """The run cannot continue; the message says when, where, why and what to change."""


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
        self.dt_next = 0.0  # the implicit integrator's proposed next step (0: dt_max)

    def grow(self, capacity):
        for f in self.FIELDS:
            old = getattr(self, f)
            new = np.zeros(capacity, dtype=old.dtype)
            new[: self.n] = old[: self.n]
            setattr(self, f, new)

    def particles(self):
        """The arrays as the kernels take them (views, so the kernels update the state)."""
        return Particles(self.x, self.y, self.theta, self.g, self.gamma, self.ids)

    def live(self, field):
        return getattr(self, field)[: self.n]

    def copy(self):
        out = State(self.n, self.x.shape[0])
        for f in self.FIELDS:
            getattr(out, f)[:] = getattr(self, f)
        out.next_id, out.t, out.dt_next = self.next_id, self.t, self.dt_next
        return out


def initial_state(cfg):
    """``n_initial`` randomly oriented particles near the centre, bounding circles apart."""
    rng = np.random.default_rng([cfg["seed"], 12345])
    a_d = cfg["aspect"]
    sh = shape_of(cfg["shape"])
    W, rc = sh.sizes(a_d)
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
        rb = sh.body(particle_length(g, a_d, W), W, rc)[4]
        ok = True
        for k in range(placed):
            rbk = sh.body(particle_length(st.g[k], a_d, W), W, rc)[4]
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


class Engine:
    """Steps particle states with one run's model (a validated config)."""

    def __init__(self, cfg):
        self.cfg = validate(cfg)
        self.shape = shape_of(self.cfg["shape"])
        self.model, self.grid = build(self.cfg)
        self.counters = np.zeros(N_COUNTERS, dtype=np.int64)
        # the integrators that step from Python (the explicit ones run inside dynamics.advance)
        steppers = {IMPLICIT: ImplicitStepper, RKC: ChebyshevStepper, LINEAR_IMPLICIT: LinearImplicitStepper}
        kind = steppers.get(self.model.integrator)
        self.stepper = kind(self) if kind is not None else None

    def _kernels(self):
        """The explicit kernels for the config's thread count: on one thread their serial
        twins, which load from the numba cache instead of compiling in every process
        (``engine.serial``; the same results to the bit)."""
        return serial if thread_count(self.cfg["threads"]) == 1 else D

    @property
    def width(self):
        """The particles' fixed width W."""
        return self.model.width

    @property
    def corner_radius(self):
        """The rods' corner radius R_c (0 for ellipses)."""
        return self.model.rc

    @property
    def steps(self):
        return int(self.counters[C_STEPS])

    def virial(self, st):
        """Per-particle contact virial (sxx, syy, sxy) of the state's live particles."""
        with numba_threads(self.cfg["threads"]):
            return self._kernels().snapshot_virial(st.n, self.model, self.grid, st.x, st.y, st.theta, st.g)

    def largest_contact(self, st):
        """Largest contact measure (rods: overlap depth, ellipses: chord) of the state."""
        with numba_threads(self.cfg["threads"]):
            return float(self._kernels().largest_contact(st.n, self.model, self.grid, st.x, st.y, st.theta, st.g))

    def advance(self, st, t_target):
        """Advance ``st`` in place to ``t_target`` (growing its capacity as needed) or
        until the engine stops, on the config's ``threads``; returns
        ``(status, i, j, value, particle_steps)``."""
        with numba_threads(self.cfg["threads"]):
            return self._advance(st, t_target)

    def _advance(self, st, t_target):
        work = 0.0
        while True:
            n_before, steps_before = st.n, self.counters[C_STEPS]
            if self.stepper is not None:
                status, n, next_id, t, i, j, val = self.stepper.advance(st, t_target, self.counters)
            else:
                status, n, next_id, t, i, j, val = self._kernels().advance(
                    st.n, st.particles(), st.next_id, st.t, t_target, self.model, self.grid, self.counters,
                )
            st.n, st.next_id, st.t = n, next_id, t
            work += 0.5 * (n_before + n) * (self.counters[C_STEPS] - steps_before)
            if status != D.NEED_CAPACITY:
                return status, i, j, val, work
            st.grow(4 * st.n + 64)

    def error_message(self, status, st, i, j, val):
        """What stopped the engine, where, and the config key to change."""
        where = f"at t = {st.t:.6g} (step {int(self.counters[C_STEPS])})"
        pid = lambda k: int(st.ids[k]) if 0 <= k < st.n else -1
        if status == D.ERR_NONFINITE:
            return (f"non-finite position or velocity {where} for particle id {pid(i)}: the dynamics blew up; "
                    "lower dx_max or dt_max (or dt_fixed), or check the stiffness")
        if status == D.ERR_OVERLAP:
            key = self.shape.contact_measure_key
            other = f"particle id {pid(j)}" if j >= 0 else "the wall"
            return (f"{self.shape.contact_measure} {val / self.model.width:.3g} W between particle id {pid(i)} and {other} {where} "
                    f"exceeds {key} = {self.cfg[key]}: the contacts are too soft for the pressure or the step "
                    f"too large; raise the stiffness ({self.shape.stiffness_key}) or lower dx_max / dt_max")
        if status == D.ERR_STEP and self.stepper is not None:
            limit = "" if self.cfg["step_control"] == "fixed" else f" down to dt = {val:.3g} < dt_min = {self.cfg['dt_min']}"
            return (f"the {self.stepper.name} step {self.stepper.failure}{limit} {where}: {self.stepper.remedy}")
        if status == D.ERR_STEP:
            return (f"the adaptive step needs dt = {val:.3g} < dt_min = {self.cfg['dt_min']} {where} "
                    f"(fastest particle id {pid(i)}): the system is too stiff or blowing up; "
                    "lower dt_min or the stiffness, or check the configuration")
        if status == D.ERR_COUNT:
            return (f"{int(val)} particles {where} exceed max_particles = {self.cfg['max_particles']}; "
                    "raise max_particles or shrink the domain")
        return f"unknown engine status {status} {where}"


