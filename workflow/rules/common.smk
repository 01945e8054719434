import glob
import os
import sys

from snakemake.utils import validate as validate_schema

from proliferate.run_cost import read_prior, scene_costs, scheduling_priority
from proliferate.config import PARAMETERS, RUNTIME_KEYS, ConfigError, keys_of_other_kinds, validate as validate_simulation
from proliferate.speed_accuracy import settings as speed_accuracy_settings



def config_error(message):
    """A bad config stops the workflow before any job with one line naming the key and
    what is allowed, and exit status 2 (as the proliferate CLI), never a traceback."""
    print(f"proliferate: {message}", file=sys.stderr)
    sys.exit(2)


try:
    validate_schema(config, "../schemas/config.schema.yaml")
except Exception as err:  # snakemake's WorkflowError carries the schema's message
    config_error(f"config does not match workflow/schemas/config.schema.yaml: {err}")
try:
    SIMULATION = validate_simulation(config.get("simulation") or {})
except ConfigError as err:
    config_error(f"config 'simulation': {err}")
for _key in ("shape", "aspect", "geometry", "seed"):
    if _key in (config.get("simulation") or {}):
        config_error(f"config 'simulation': '{_key}' is set by the grid; put it under 'grid'")


# One set of wildcard constraints for every rule, from the parameter table: a new shape
# or domain in proliferate.config is a valid wildcard everywhere at once.
wildcard_constraints:
    shape="|".join(PARAMETERS["shape"].choices),
    geometry="|".join(PARAMETERS["geometry"].choices),
    seed=r"\d+",
    size=r"[0-9.]+",


ANALYSIS_DEFAULTS = {"steady_state_from": 10.0, "centre_band": 3.0, "profile_bins": 12, "flow_lag": 0.2,
                     "local_velocity_lag": 0.1, "local_velocity_neighbours": 20,
                     "overlap_median_bound": 0.02, "overlap_largest_bound": 0.10}
ANIMATION = dict({"every": 1, "fps": 12}, **(config.get("animation") or {}))
ANALYSIS = dict(ANALYSIS_DEFAULTS, **(config.get("analysis") or {}))


def analysis_params(wildcards=None):
    """Analysis settings as sorted builtins (a params: entry: changing one re-runs the
    statistics, aggregates and figures, not the simulations)."""
    return {k: ANALYSIS[k] for k in sorted(ANALYSIS)}


def fmt(value):
    """One spelling per number in paths: 1, 1.0 and 1.00 all become '1'; the short form
    only when it reads back as the same float, else every digit (4/3 is
    '1.3333333333333333', never '1.33333'), so two values never share a run and the
    value parsed back from a name is exactly the configured one."""
    v = float(value)
    short = f"{v:g}"
    return short if float(short) == v else repr(v)


def run_name(shape, geometry, aspect, seed):
    return f"{shape}_{geometry}_ad{fmt(aspect)}_seed{int(seed)}"


def grid_runs():
    g = config["grid"]
    return [
        (shape, geometry, aspect, seed)
        for shape in g["shape"]
        for geometry in g["geometry"]
        for aspect in g["aspect"]
        for seed in g["seeds"]
    ]


def _check_consistency():
    """Values that are each valid but do not fit together: every run of the grid is
    validated as the engine will see it (seed region inside each domain), and the lags
    of the analysis must be whole numbers of snapshot intervals."""
    for shape, geometry, aspect, seed in grid_runs():
        try:
            validate_simulation(dict(SIMULATION, shape=shape, geometry=geometry, aspect=aspect, seed=seed))
        except ConfigError as err:
            config_error(f"config 'simulation' for the {geometry} runs of the grid: {err}")
    interval = SIMULATION["snapshot_interval"]
    for key in ("flow_lag", "local_velocity_lag"):
        ratio = ANALYSIS[key] / interval
        if ratio < 1 - 1e-9 or abs(ratio - round(ratio)) > 1e-6:
            config_error(f"config 'analysis.{key}': {ANALYSIS[key]:g} must be a whole multiple of "
                         f"simulation.snapshot_interval = {interval:g} (frames are only that far apart)")


_check_consistency()


def all_trajectories():
    return [f"results/runs/{run_name(*r)}.nc" for r in grid_runs()]


def channel_stats():
    return [f"results/stats/{run_name(*r)}.nc" for r in grid_runs() if r[1] == "channel"]


def disk_stats():
    return [f"results/stats/{run_name(*r)}.nc" for r in grid_runs() if r[1] == "disk"]


def packing_stats():
    return [f"results/stats/packing/{run_name(*r)}.nc" for r in grid_runs()]


def local_velocity_stats():
    return [f"results/stats/local_velocity/{run_name(*r)}.nc" for r in grid_runs()]


def overlap_stats():
    return [f"results/stats/overlap/{run_name(*r)}.nc" for r in grid_runs()]


def claims_inputs(wildcards=None):
    """The aggregates the grid makes (a grid without disks has no disk aggregate)."""
    out = {"packing": "results/aggregates/packing.nc", "local_velocity": "results/aggregates/local_velocity.nc",
           "overlap": "results/aggregates/overlap.nc"}
    if channel_stats():
        out["channel"] = "results/aggregates/channel.nc"
    if disk_stats():
        out["disk"] = "results/aggregates/disk.nc"
    return out


def animated_runs():
    """Runs to animate: those of the config's list that are in the grid (a config given
    with --configfile inherits the default's list, which must not add simulations), else
    the grid's first channel and first disk run."""
    in_grid = [run_name(*r) for r in grid_runs()]
    wanted = [run_name(r["shape"], r["geometry"], r["aspect"], r["seed"]) for r in ANIMATION.get("runs", [])]
    kept = [name for name in wanted if name in in_grid]
    for name in sorted(set(wanted) - set(kept)):
        print(f"config 'animation.runs': {name} is not in the grid; not animated", file=sys.stderr)
    if kept:
        return kept
    picked = {}
    for r in grid_runs():
        picked.setdefault(r[1], run_name(*r))
    return [picked[g] for g in sorted(picked)]


def snapshot_trajectories():
    """Figures 1 and 3A: the runs of each shape and geometry at the smallest and largest
    a_d (first seed)."""
    g = config["grid"]
    seed = min(g["seeds"])
    aspects = sorted({min(g["aspect"]), max(g["aspect"])})
    return [f"results/runs/{run_name(shape, geometry, a, seed)}.nc"
            for geometry in g["geometry"] for shape in g["shape"] for a in aspects]


def all_figures():
    figs = []
    if channel_stats():
        figs += [f"results/figures/fig1_channel_snapshots.{ext}" for ext in ("png", "pdf")]
    if channel_stats():
        figs += [f"results/figures/fig2_channel_order_stress.{ext}" for ext in ("png", "pdf")]
    if disk_stats():
        figs += [f"results/figures/fig3_disk_statistics.{ext}" for ext in ("png", "pdf")]
    if channel_stats():
        figs += [f"results/figures/fig4_packing.{ext}" for ext in ("png", "pdf")]
    figs += [f"results/figures/fig5_local_velocity.{ext}" for ext in ("png", "pdf")]
    figs += [f"results/figures/diag_overlap.{ext}" for ext in ("png", "pdf")]
    figs += [f"results/animations/{name}.gif" for name in animated_runs()]
    return figs


def simulation_params(**overrides):
    """Every simulation parameter of one run (the config's, then ``overrides``), as
    sorted plain builtins: a params: entry, so that changing any of them re-runs exactly
    the runs it affects. Left out, never a reason to re-run: runtime keys, and the keys of
    the other shapes and domains, which the run does not read (its engine records their
    defaults)."""
    cfg = dict(SIMULATION, **overrides)
    other = keys_of_other_kinds(cfg["shape"], cfg["geometry"])
    return {k: cfg[k] for k in sorted(cfg) if k not in RUNTIME_KEYS and k not in other}


def simulation_priority(wildcards):
    """Start the dearest simulations first, so that the cores do not wait on one long run
    at the end: a run's priority is what its scene (any seed) cost before in this working
    directory, a scene never run counts as the dearest (snakemake runs higher priorities
    first); in a fresh clone, without benchmark files, what the scene cost in a measured
    reproduction (workflow/cost_prior.tsv, other a_d interpolated between its scenes)."""
    return scheduling_priority(PREVIOUS_COSTS, wildcards.shape, wildcards.geometry, wildcards.aspect, PRIOR_COSTS)


# read once when the workflow loads, not once per job (a paper-scale grid has 300 runs)
PREVIOUS_COSTS = scene_costs(os.path.join("benchmarks", "simulate"))
PRIOR_COSTS = read_prior(os.path.join(workflow.basedir, "workflow", "cost_prior.tsv"))


def run_config(wildcards):
    """One run of the grid."""
    return simulation_params(shape=wildcards.shape, geometry=wildcards.geometry,
                             aspect=float(wildcards.aspect), seed=int(wildcards.seed))


# Which parts of the package each stage runs (a module, or a subpackage folder).
# Folders are globbed, so a new module in them is an input at once.  The contact oracles
# live under tests/oracles and are an input of the solver study only.
ENGINE_SOURCES = ("__init__.py", "_numba.py", "config.py", "param.py", "io.py", "shapes", "domains", "engine", "contacts")
ANALYSIS_SOURCES = ENGINE_SOURCES + ("analysis", "growth.py", "studies")
PLOT_SOURCES = ("plots",)


def package_sources(parts):
    """Source files of the given parts of the package: editing one re-runs exactly the
    rules that use it."""
    root = os.path.join(workflow.basedir, "src", "proliferate")
    files = []
    for part in parts:
        path = os.path.join(root, part)
        files += glob.glob(os.path.join(path, "**", "*.py"), recursive=True) if os.path.isdir(path) else [path]
    return sorted(files)


# The speed/accuracy target (workflow/rules/speed_accuracy.smk)
try:
    SA = speed_accuracy_settings(config.get("speed_accuracy"))
except ValueError as err:
    config_error(str(err))
SA_DIR = "results/speed_accuracy"
SA_FIGURES = ("integrators", "stiffness", "contacts", "scaling", "scene")


def sa_scene_runs():
    """Scene-size runs: channels of each width and disks of each radius, per shape."""
    s = SA["scene"]
    sizes = [("channel", w) for w in s["widths"]] + [("disk", r) for r in s["disk_radii"]]
    return [f"{SA_DIR}/scene/stats/{shape}_{geometry}{fmt(size)}.nc" for shape in s["shapes"] for geometry, size in sizes]


def sa_scene_config(wildcards):
    """One scene-size run: the grid's simulation settings, the study's shape, a_d and
    t_end, and the domain of the given size (a channel is 1.5 widths long)."""
    size = float(wildcards.size)
    domain = (dict(channel_width=size, channel_length=1.5 * size) if wildcards.geometry == "channel"
              else dict(disk_radius=size))
    return simulation_params(shape=wildcards.shape, geometry=wildcards.geometry, seed=0,
                             aspect=float(SA["scene"]["shapes"][wildcards.shape]), t_end=float(SA["scene"]["t_end"]),
                             **domain)
