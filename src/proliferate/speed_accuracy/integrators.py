"""Time stepping and stiffness: error against cost on one shared colony state.

A colony is grown to ``t_start`` with the reference stepping, then every method evolves
that same state for ``duration``. Observables of the end state (channel centre band):
``Q_yy``, the stress anisotropy ``sigma_xx / sigma_yy``, the packing fraction and the
largest contact overlap (rods: depth, ellipses: chord; in units of W). Errors are
against a converged reference (Heun with a much smaller step); cost is wall seconds per
unit of simulated time (1/<gamma>, about one cell lifetime). A method that blows up is
stopped by the engine's own checks and recorded with its message, never as a number.
"""

import logging
import time

import numpy as np
import xarray as xr

from .. import analysis as A
from ..config import validate
from ..engine import dynamics as D
from ..engine import Engine, initial_state
from ..shapes import particle_length
from ..shapes import shape as shape_of

OBSERVABLES = ("Q_yy", "stress_anisotropy", "packing_fraction", "max_overlap")
log = logging.getLogger("proliferate")


def _advance_to(engine, st, t_target):
    """Advance ``st`` in place to ``t_target``; returns (status, message, steps)."""
    steps0 = engine.steps
    status, i, j, val, _work = engine.advance(st, t_target)
    msg = "" if status == D.OK else engine.error_message(status, st, i, j, val)
    return status, msg, engine.steps - steps0


def colony_state(cfg, t_start):
    """The colony of ``cfg`` at ``t_start`` (grown with cfg's own stepping)."""
    engine = Engine(cfg)
    st = initial_state(engine.cfg)
    status, msg, _ = _advance_to(engine, st, t_start)
    if status != D.OK:
        raise RuntimeError(f"preparing the study's colony failed: {msg}")
    return st


def evolve(cfg, st0, duration):
    """Evolve a copy of ``st0`` for ``duration`` with ``cfg``'s stepping.

    Returns ``(state, seconds, steps, message)``; ``message`` is empty unless the
    engine stopped the run. A short warm-up run first keeps compilation out of the time.
    """
    engine = Engine(cfg)
    _advance_to(engine, st0.copy(), st0.t + min(duration, 2 * engine.cfg["dt_fixed"], 1e-3))
    engine.counters[:] = 0
    st = st0.copy()
    t0 = time.perf_counter()
    status, msg, steps = _advance_to(engine, st, st0.t + duration)
    return st, time.perf_counter() - t0, steps, msg


def observables(cfg, st, band):
    """End-state observables in the channel's central band |y| < band."""
    engine = Engine(cfg)
    c = engine.cfg
    x, y, th, g = (st.live(f) for f in ("x", "y", "theta", "g"))
    W = engine.width
    sxx, syy, sxy = engine.virial(st)
    s = A.channel_centre_stress(y, sxx, syy, sxy, c["channel_width"], band)
    length = particle_length(g, c["aspect"], W)
    areas = A.particle_areas(length, c["shape"], c["aspect"])
    inside = np.abs(y) < band
    return {"Q_yy": A.channel_order(y, th, band),
            "stress_anisotropy": float(s[0] / s[1]),
            "packing_fraction": float(areas[inside].sum() / (c["channel_width"] * 2 * band)),
            "max_overlap": engine.largest_contact(st) / W}


def method_label(m):
    if m["step_control"] == "fixed":
        step = f"dt={m['dt_fixed']:g}"
    elif m["integrator"] in ("euler", "heun"):
        step = f"dx_max={m['dx_max']:g}"
    else:  # the methods whose adaptive step is set by an error estimate
        step = f"step_error={m['step_error']:g}"
    return f"{m['integrator']} {m['step_control']} {step}"


def _measure(cfg, st0, duration, band):
    """Evolve ``st0`` with ``cfg``: (seconds and steps per unit time, observables, message);
    observables are NaN when the engine stopped the run."""
    st, sec, steps, msg = evolve(cfg, st0, duration)
    obs = {k: np.nan for k in OBSERVABLES} if msg else observables(cfg, st, band)
    return sec / duration, steps / duration, obs, msg


def integrator_study(scene, methods, reference, t_start, duration, band, stiffness_factors=()):
    """Dataset over ``method`` (and, for the stiffness scan, ``stiffness_factor``).

    ``scene``: run config of the colony (shape, aspect, channel, ...); ``methods`` and
    ``reference``: dicts of stepping keys (integrator, step_control, dx_max, dt_fixed,
    dt_max); ``stiffness_factors``: multiples of the scene's stiffness, each run with the
    scene's own (default) stepping and compared with factor 1.
    """
    base = validate(scene)
    ref_cfg = dict(base, **reference)
    ref_label = method_label(validate(ref_cfg))
    st0 = colony_state(ref_cfg, t_start)
    log.info("%s colony at t = %g: %d particles", base["shape"], t_start, st0.n)
    ref_rate, _steps, ref, msg = _measure(ref_cfg, st0, duration, band)
    if msg:
        raise RuntimeError(f"the reference run failed: {msg}")
    log.info("reference %s: %.2f s per lifetime", ref_label, ref_rate)
    names, rows = [], []
    for number, m in enumerate(methods, 1):
        cfg = dict(base, **m)
        names.append(method_label(validate(cfg)))
        rows.append(_measure(cfg, st0, duration, band))
        log.info("method %d/%d %s: %.2f s per lifetime%s", number, len(methods), names[-1], rows[-1][0],
                 f", stopped: {rows[-1][3][:80]}" if rows[-1][3] else "")
    data = {
        "seconds_per_lifetime": ("method", [r[0] for r in rows], {"units": "s", "long_name": "wall time per unit simulated time"}),
        "steps_per_lifetime": ("method", [r[1] for r in rows], {"units": "1"}),
        "failed": ("method", [bool(r[3]) for r in rows]),
        "message": ("method", [r[3] for r in rows]),
    }
    for k in OBSERVABLES:
        vals = np.array([r[2][k] for r in rows])
        data[k] = ("method", vals, {"units": "1"})
        data[f"{k}_error"] = ("method", np.abs(vals - ref[k]), {"units": "1", "long_name": f"|{k} - reference|"})
        data[f"{k}_reference"] = ((), ref[k])
    ds = xr.Dataset(data, coords={"method": names,
                                  "integrator": ("method", [m["integrator"] for m in methods]),
                                  "step_control": ("method", [m["step_control"] for m in methods])})
    ds.attrs.update(shape=base["shape"], aspect=float(base["aspect"]), n_particles=int(st0.n), t_start=float(t_start),
                    duration=float(duration), band=float(band), reference=ref_label,
                    reference_seconds_per_lifetime=ref_rate)
    if stiffness_factors:
        ds = ds.merge(_stiffness_scan(base, st0, duration, band, stiffness_factors))
    return ds


def _stiffness_scan(base, st0, duration, band, factors):
    key = shape_of(base["shape"]).stiffness_key
    rows = [_measure(dict(base, **{key: base[key] * f}), st0, duration, band) for f in factors]
    data = {"stiffness_seconds_per_lifetime": ("stiffness_factor", [r[0] for r in rows], {"units": "s"}),
            "stiffness_steps_per_lifetime": ("stiffness_factor", [r[1] for r in rows], {"units": "1"}),
            "stiffness_message": ("stiffness_factor", [r[3] for r in rows])}
    for k in OBSERVABLES:
        data[f"stiffness_{k}"] = ("stiffness_factor", [r[2][k] for r in rows], {"units": "1"})
    return xr.Dataset(data, coords={"stiffness_factor": ("stiffness_factor", list(factors), {"long_name": f"multiple of {key} = {base[key]:g}"})})
