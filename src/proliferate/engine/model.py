"""A run's model as the numba kernels take it: named records instead of index-coded
arrays, built from a validated config.

``Model`` holds the physics and the step control, ``Grid`` the cell list, ``Work`` the
per-particle scratch of one force evaluation, ``Particles`` the state arrays.  All are
named tuples, which numba compiles to plain structs (and caches).
"""

from collections import namedtuple

import numpy as np

from .._numba import jit
from ..contacts.rounded_rect import contact_smoothing
from ..domains import domain
from ..shapes import shape as shape_of
from ..stiffness import effective_stiffness

EULER, HEUN, IMPLICIT, RKC, LINEAR_IMPLICIT = 0, 1, 2, 3, 4
INTEGRATORS = {"euler": EULER, "heun": HEUN, "implicit": IMPLICIT, "rkc": RKC, "linear_implicit": LINEAR_IMPLICIT}

Model = namedtuple("Model", (
    "shape",         # Shape.code
    "a_d", "width", "rc", "stiffness", "friction",
    "smoothing",     # rods: contact point rule, 0 closest points ... 1 load centroid;
                     # ellipses: the onset chord c_0 (absolute length, 0: the chord law)
    "deep_counter",  # which counter a deep contact of this shape increments
    "integrator", "adaptive", "dx_max", "dt_min", "dt_max", "dt_fixed",
    "seed", "g_min", "g_max", "noise",
    "max_measure",   # largest allowed contact measure (absolute length)
    "max_n",
    "domain",        # Domain.code
    "removal_size",  # Domain.removal_size()
    "wall_x",        # side walls at x = +-wall_x, 0 if none
    "period",        # period across (x), 0 if none
))

Grid = namedtuple("Grid", ("x0", "y0", "cell", "nx", "ny", "period", "grows"))

Particles = namedtuple("Particles", ("x", "y", "theta", "g", "gamma", "ids"))

Work = namedtuple("Work", (
    "L", "c", "s", "hx", "hy", "rb", "mut", "mur",  # geometry and mobilities
    "fx", "fy", "tau", "sxx", "syy", "sxy",          # forces and virial
    "vx", "vy", "om",                                # velocities
))

# event counters (cumulative over a run), in the order of the trajectory attributes
COUNTERS = ("n_steps", "n_contacts", "n_frame_penetrations", "n_contained", "n_crossing4",
            "n_wall_contacts", "n_divisions", "n_removed")
C_STEPS, C_CONTACTS, C_FRAME_PENETRATIONS, C_CONTAINED, C_CROSSING4, C_WALL_CONTACTS, C_DIVISIONS, C_REMOVED = range(8)
N_COUNTERS = len(COUNTERS)


@jit()
def new_work(cap):
    e = np.empty
    return Work(e(cap), e(cap), e(cap), e(cap), e(cap), e(cap), e(cap), e(cap),
                e(cap), e(cap), e(cap), e(cap), e(cap), e(cap), e(cap), e(cap), e(cap))


@jit()
def new_particles(cap):
    e = np.empty
    return Particles(e(cap), e(cap), e(cap), e(cap), e(cap), np.empty(cap, dtype=np.int64))


def _smoothing(cfg, sh, width):
    """The shape's one regularisation parameter (``Model.smoothing``)."""
    if sh.name == "ellipse":
        return float(cfg["ellipse_onset_chord"]) * width
    return contact_smoothing(cfg["rod_contact_point"], cfg["rod_contact_smoothing"])


def build(cfg):
    """(Model, Grid) of a validated config."""
    sh = shape_of(cfg["shape"])
    dom = domain(cfg)
    a_d = float(cfg["aspect"])
    W, rc = sh.sizes(a_d)
    x0, y0, cell, nx, ny, grows = dom.cell_grid(sh.interaction_range(a_d))
    period = float(dom.period_x or 0.0)
    model = Model(
        shape=int(sh.code), a_d=a_d, width=W, rc=rc, stiffness=effective_stiffness(cfg),
        friction=float(cfg["friction"]), smoothing=_smoothing(cfg, sh, W),
        deep_counter=int(COUNTERS.index(sh.deep_counter)),
        integrator=int(INTEGRATORS[cfg["integrator"]]), adaptive=cfg["step_control"] == "adaptive",
        dx_max=float(cfg["dx_max"]), dt_min=float(cfg["dt_min"]), dt_max=float(cfg["dt_max"]),
        dt_fixed=float(cfg["dt_fixed"]), seed=int(cfg["seed"]), g_min=float(cfg["growth_rate_min"]),
        g_max=float(cfg["growth_rate_max"]), noise=float(cfg["division_angle_noise"]),
        max_measure=float(cfg[sh.contact_measure_key]) * W, max_n=int(cfg["max_particles"]),
        domain=int(dom.code), removal_size=float(dom.removal_size()), wall_x=float(dom.wall_x or 0.0),
        period=period,
    )
    grid = Grid(x0=float(x0), y0=float(y0), cell=float(cell), nx=int(nx), ny=int(ny), period=period, grows=bool(grows))
    return model, grid
