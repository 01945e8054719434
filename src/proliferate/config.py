"""Simulation parameters: one table that gives defaults, validation, ``--help`` and docs.

Every key is flat (``channel_width``, not ``channel: {width: ...}``) so that it can be
set from the command line as ``--set channel_width=40`` and from YAML alike.  Units are
the model's reduced units (MODEL.md): length with a rod's birth area equal to 1, time in
mean growth times ``1/<gamma>``, friction per unit area ``zeta``.
"""

import json
import os

import yaml

from . import domains, shapes
from .contacts.rounded_rect import contact_smoothing
from .param import ConfigError, Param

P = Param
_GENERAL = {
    # what is simulated
    "shape": P("rod", str, "particle shape: rounded rectangle or ellipse", choices=shapes.NAMES),
    "aspect": P(2.0, float, "division aspect ratio a_d (length/width at division)", minimum=0.1, maximum=20.0),
    "geometry": P("channel", str, "domain: channel with open ends (periodic sides or walls), or absorbing disk", choices=domains.NAMES),
    "seed": P(0, int, "random seed: initial particles and every growth rate", minimum=0),
    "t_end": P(6.0, float, "simulated time to run", "1/<gamma>", minimum=0.0, exclusive_minimum=True),
    "snapshot_interval": P(0.1, float, "time between written frames", "1/<gamma>", minimum=0.0, exclusive_minimum=True),
    # growth and division
    "growth_rate_min": P(0.75, float, "lower bound of the uniform growth-rate distribution", "<gamma>", minimum=0.0, exclusive_minimum=True),
    "growth_rate_max": P(1.25, float, "upper bound of the uniform growth-rate distribution (paper prints 4/5; 5/4 reproduces <g> = 0.4414)", "<gamma>", minimum=0.0, exclusive_minimum=True),
    "division_angle_noise": P(0.0, float, "standard deviation of the daughters' angle kick at division", "rad", minimum=0.0, ours=True),
    "n_initial": P(4, int, "number of randomly oriented particles at t = 0", minimum=1, maximum=1000, ours=True),
    "seed_radius": P(3.0, float, "initial particles are placed in a disk of this radius at the centre (a length, not a multiple of W)", "1", minimum=0.0, exclusive_minimum=True, ours=True),
    # mechanics
    "stiffness_scaling": P("fixed", str, "fixed: the shape's stiffness key as given; central_pressure: that key times the scene's mean-field central pressure over the default channel's, so overlaps stay as small on every domain size (proliferate.stiffness)", choices=("fixed", "central_pressure"), ours=True),
    "friction": P(1.0, float, "substrate friction per unit area zeta (mu_t = 1/(zeta A), mu_r = 1/(zeta J))", minimum=0.0, exclusive_minimum=True, ours=True),
    # time stepping
    "integrator": P("euler", str, "explicit Euler, Heun (second order, two force evaluations per step), implicit (backward Euler solved by Newton, step set by step_error), linear_implicit (one linearised backward-Euler solve per step, step set by step_error), or rkc (Runge-Kutta-Chebyshev: explicit, stable far beyond Euler's step, step set by step_error)", choices=("euler", "heun", "implicit", "linear_implicit", "rkc"), ours=True),
    "step_control": P("adaptive", str, "adaptive: dt = clamp(dx_max / v_max, dt_min, dt_max); fixed: dt = dt_fixed", choices=("adaptive", "fixed"), ours=True),
    "dx_max": P(0.005, float, "adaptive step: largest displacement of any outline point per step (a length, not a multiple of W)", "1", minimum=0.0, exclusive_minimum=True, ours=True),
    "dt_min": P(1e-7, float, "adaptive step: smallest allowed step; needing a smaller one stops the run", "1/<gamma>", minimum=0.0, exclusive_minimum=True, ours=True),
    "dt_max": P(5e-3, float, "adaptive step: largest step", "1/<gamma>", minimum=0.0, exclusive_minimum=True, ours=True),
    "dt_fixed": P(1e-4, float, "fixed step size", "1/<gamma>", minimum=0.0, exclusive_minimum=True, ours=True),
    "step_error": P(1e-3, float, "implicit, linear_implicit and rkc: largest local error estimate dt/2 |v(t+dt) - v(t)| of any outline point per step (a length; linear_implicit filters the velocity change through its linear system)", "1", minimum=0.0, exclusive_minimum=True, ours=True),
    "implicit_tol": P(1e-5, float, "implicit: Newton converged when every outline point's residual displacement is below this length (a force residual below implicit_tol / (dt mu_t))", "1", minimum=0.0, exclusive_minimum=True, ours=True),
    "rkc_damping": P(0.05, float, "rkc: damping eta of the Chebyshev polynomial (w0 = 1 + eta/s^2); a larger eta shrinks stiff modes more per step (|P| <= 0.95 at 0.05, 0.46 at 1, 0.27 at 2) for more stages (the stability interval per stage^2 falls from 1.94 to 1.26 and 0.96)", "1", minimum=0.0, exclusive_minimum=True, maximum=10.0, ours=True),
    "rkc_max_stages": P(100, int, "rkc: most stages (force evaluations) per step; a step that needs more for stability is shortened", minimum=1, ours=True),
    "neighbour_skin": P(0.5, float, "implicit, linear_implicit and rkc: pair lists are made with bounding circles widened by this many W and reused until some particle moves (plus grows) by half of it; 0 makes a fresh list at every force evaluation (euler and heun always do)", "W", minimum=0.0, ours=True),
    "implicit_max_newton": P(12, int, "implicit: Newton iterations before the step is rejected and halved", minimum=1, ours=True),
    # safety
    "max_particles": P(300_000, int, "stop if the particle count exceeds this", minimum=1),
    # running
    "checkpoint_interval": P(300.0, float, "wall-clock seconds between checkpoints", "s", minimum=0.0),
    "progress_interval": P(10.0, float, "wall-clock seconds between progress lines", "s", minimum=0.0),
    "threads": P(0, int, "numba threads (0: all cores)", minimum=0),
}


def _gather():
    """The general keys, each domain's and each shape's, in the order of the docs."""
    out = {}
    for key, p in _GENERAL.items():
        if key == "friction":  # mechanics: each shape's contact law first
            for sh in shapes.SHAPES.values():
                out.update(sh.parameters)
        out[key] = p
        if key == "seed_radius":
            for d in domains.DOMAINS.values():
                out.update(d.parameters)
    return out


PARAMETERS = _gather()


def keys_of_other_kinds(shape, geometry):
    """The keys another shape or another domain declares: a run of ``shape`` in
    ``geometry`` never reads them (its engine fills in their defaults), so the workflow
    leaves them out of its parameters and changing one re-runs no simulation of another
    kind (an ellipse key no rod run, a disk key no channel run)."""
    out = set()
    for name, sh in shapes.SHAPES.items():
        if name != shape:
            out.update(sh.parameters)
    for name, d in domains.DOMAINS.items():
        if name != geometry:
            out.update(d.parameters)
    return out


# Keys that never change the simulated numbers (they may differ between a run and its resume).
RUNTIME_KEYS = ("checkpoint_interval", "progress_interval", "threads")


def defaults():
    return {k: p.default for k, p in PARAMETERS.items()}


def _coerce(key, value):
    p = PARAMETERS[key]
    if p.kind is bool:
        if isinstance(value, bool):
            return value
        if isinstance(value, str) and value.lower() in ("true", "false", "1", "0", "yes", "no"):
            return value.lower() in ("true", "1", "yes")
        raise ConfigError(f"config key '{key}': expected true or false, got {value!r}")
    if p.kind is int:
        if isinstance(value, bool):
            raise ConfigError(f"config key '{key}': expected an integer, got {value!r}")
        if isinstance(value, int):
            return value
        if isinstance(value, float) and value.is_integer():
            return int(value)
        if isinstance(value, str):
            try:
                return int(value)
            except ValueError:
                pass
        raise ConfigError(f"config key '{key}': expected an integer, got {value!r}")
    if p.kind is float:
        if isinstance(value, bool):
            raise ConfigError(f"config key '{key}': expected a number, got {value!r}")
        try:
            return float(value)
        except (TypeError, ValueError):
            raise ConfigError(f"config key '{key}': expected a number, got {value!r}") from None
    if not isinstance(value, str):
        raise ConfigError(f"config key '{key}': expected one of {', '.join(p.choices)}, got {value!r}")
    return value


def _check_range(key, value):
    p = PARAMETERS[key]
    if p.choices and value not in p.choices:
        raise ConfigError(f"config key '{key}': {value!r} is not allowed; allowed values: {', '.join(p.choices)}")
    if p.minimum is not None:
        if value < p.minimum or (p.exclusive_minimum and value == p.minimum):
            rel = ">" if p.exclusive_minimum else ">="
            raise ConfigError(f"config key '{key}': {value!r} is out of range; it must be {rel} {p.minimum}")
    if p.maximum is not None and value > p.maximum:
        raise ConfigError(f"config key '{key}': {value!r} is out of range; it must be <= {p.maximum}")
    if value != value:  # NaN
        raise ConfigError(f"config key '{key}': NaN is not allowed")


def validate(cfg):
    """Return a complete, type-checked copy of ``cfg`` (defaults filled in)."""
    unknown = sorted(set(cfg) - set(PARAMETERS))
    if unknown:
        raise ConfigError(
            f"unknown config key(s): {', '.join(unknown)}; allowed keys: {', '.join(PARAMETERS)}"
        )
    out = defaults()
    for key, value in cfg.items():
        v = _coerce(key, value)
        _check_range(key, v)
        out[key] = v
    if out["growth_rate_max"] < out["growth_rate_min"]:
        raise ConfigError("config keys 'growth_rate_min'/'growth_rate_max': the minimum exceeds the maximum")
    if out["dt_max"] < out["dt_min"]:
        raise ConfigError("config keys 'dt_min'/'dt_max': dt_min exceeds dt_max")
    try:
        contact_smoothing(out["rod_contact_point"], out["rod_contact_smoothing"])
    except ValueError as err:
        raise ConfigError(f"config keys 'rod_contact_point'/'rod_contact_smoothing': {err}") from None
    if out["ellipse_onset_chord"] > 0.0 and out["shape"] == "ellipse" and out["channel_walls"]:
        raise ConfigError("config keys 'ellipse_onset_chord'/'channel_walls': the onset ramp acts on pair "
                          "contacts only, not on walls; set ellipse_onset_chord: 0 or channel_walls: false")
    _check_domain(out)
    return out


def _check_domain(cfg):
    """What the run's domain needs of the config (seed region inside it, room for the
    cell list): each domain says (``Domain.check``)."""
    cutoff = shapes.shape(cfg["shape"]).interaction_range(cfg["aspect"])
    domains.domain_class(cfg["geometry"]).check(cfg, cutoff)
    if cfg["stiffness_scaling"] != "fixed":
        try:
            domains.domain(cfg).central_pressure(1.0, 1.0)
        except ValueError as err:
            raise ConfigError(f"'stiffness_scaling' = {cfg['stiffness_scaling']!r}: {err}") from None


def load_yaml(path):
    if not os.path.exists(path):
        raise ConfigError(f"config file {path!r} does not exist")
    with open(path) as fh:
        data = yaml.safe_load(fh) or {}
    if not isinstance(data, dict):
        raise ConfigError(f"config file {path!r} must hold a mapping of keys to values")
    return data


def parse_set(items):
    """``["key=value", ...]`` from ``--set`` into a dict (values parsed as YAML scalars)."""
    out = {}
    for item in items or ():
        if "=" not in item:
            raise ConfigError(f"--set expects key=value, got {item!r}")
        key, raw = item.split("=", 1)
        key = key.strip()
        if key not in PARAMETERS:
            raise ConfigError(f"unknown config key '{key}' in --set; allowed keys: {', '.join(PARAMETERS)}")
        out[key] = yaml.safe_load(raw)
    return out


def physics_json(cfg):
    """Sorted JSON of the keys that determine the simulated numbers (for hashes/checks)."""
    return json.dumps({k: v for k, v in sorted(cfg.items()) if k not in RUNTIME_KEYS}, sort_keys=True)


def help_table():
    """Human-readable list of all keys, for ``--help`` and the docs."""
    lines = []
    for key, p in PARAMETERS.items():
        allowed = f" {{{', '.join(p.choices)}}}" if p.choices else ""
        unit = "" if p.unit == "1" else f" [{p.unit}]"
        mark = " (ours)" if p.ours else ""
        lines.append(f"  {key} = {p.default!r}{allowed}{unit}: {p.help}{mark}")
    return "\n".join(lines)


def markdown_table():
    """The configuration reference of README.md (a test keeps the two in step)."""
    rows = ["| key | default | unit | allowed | meaning |", "|---|---|---|---|---|"]
    for key, p in PARAMETERS.items():
        if p.choices:
            allowed = ", ".join(p.choices)
        elif p.kind is bool:
            allowed = "true, false"
        else:
            lo = "" if p.minimum is None else (f"> {p.minimum}" if p.exclusive_minimum else f">= {p.minimum}")
            hi = "" if p.maximum is None else f"<= {p.maximum}"
            allowed = ", ".join(x for x in (lo, hi) if x)
        default = str(p.default).lower() if isinstance(p.default, bool) else p.default
        mark = " **(ours)**" if p.ours else ""
        meaning = p.help.replace("|", "\\|")  # a bare | would end the table cell
        rows.append(f"| `{key}` | `{default}` | {p.unit} | {allowed} | {meaning}{mark} |")
    return "\n".join(rows)


def json_schema():
    """JSON schema of the simulation keys (used by the workflow's config schema)."""
    props = {}
    for key, p in PARAMETERS.items():
        t = {str: "string", int: "integer", float: "number", bool: "boolean"}[p.kind]
        s = {"type": t, "default": p.default, "description": p.help}
        if p.choices:
            s["enum"] = list(p.choices)
        if p.minimum is not None:
            s["exclusiveMinimum" if p.exclusive_minimum else "minimum"] = p.minimum
        if p.maximum is not None:
            s["maximum"] = p.maximum
        props[key] = s
    return {"type": "object", "properties": props, "additionalProperties": False}
