"""The engine: a run's model as the numba kernels take it, the particle state, and
stepping that state; nothing here touches a file (``simulation.Run`` persists).

``Engine(cfg)`` holds the kernels' parameter arrays and the run's event counters;
``engine.advance(state, t)`` steps a :class:`State` in place until ``t`` or until the
dynamics stop it, and ``engine.error_message`` says what stopped it and which key to
change.  ``initial_state(cfg)`` places the founders.
"""

import numpy as np

from ..config import validate
from ..domains import period_x
from ..shapes import ROD, SHAPES, bounding_radius, interaction_range, particle_length, run_geometry
from . import dynamics as D
from .rng import growth_rate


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


class Engine:
    """Steps particle states with one run's model (a validated config)."""

    def __init__(self, cfg):
        self.cfg = validate(cfg)
        self.ip, self.fp = model_arrays(self.cfg)
        self.counters = np.zeros(D.N_COUNTERS, dtype=np.int64)

    @property
    def width(self):
        """The particles' fixed width W."""
        return float(self.fp[D.F_WIDTH])

    @property
    def corner_radius(self):
        """The rods' corner radius R_c (0 for ellipses)."""
        return float(self.fp[D.F_RC])

    @property
    def steps(self):
        return int(self.counters[D.C_STEPS])

    def virial(self, st):
        """Per-particle contact virial (sxx, syy, sxy) of the state's live particles."""
        return D.snapshot_virial(st.n, self.ip, self.fp, st.x, st.y, st.theta, st.g)

    def largest_contact(self, st):
        """Largest contact measure (rods: overlap depth, ellipses: chord) of the state."""
        return float(D.largest_contact(st.n, self.ip, self.fp, st.x, st.y, st.theta, st.g))

    def advance(self, st, t_target):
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


