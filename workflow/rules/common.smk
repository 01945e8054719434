import glob
import os

from snakemake.utils import validate as validate_schema

from proliferate.config import ConfigError, validate as validate_simulation

validate_schema(config, "../schemas/config.schema.yaml")
try:
    SIMULATION = validate_simulation(config.get("simulation") or {})
except ConfigError as err:
    raise ValueError(f"config 'simulation': {err}") from None
for _key in ("shape", "aspect", "geometry", "seed"):
    if _key in (config.get("simulation") or {}):
        raise ValueError(f"config 'simulation': '{_key}' is set by the grid; put it under 'grid'")


def fmt(value):
    """One spelling per number in paths: 1, 1.0 and 1.00 all become '1'."""
    return f"{float(value):g}"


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


def all_trajectories():
    return [f"results/runs/{run_name(*r)}.nc" for r in grid_runs()]


def run_config(wildcards):
    """Every simulation parameter of one run, as sorted plain builtins (a params: entry,
    so that changing any of them re-runs exactly the runs it affects)."""
    cfg = dict(SIMULATION)
    cfg.update(shape=wildcards.shape, geometry=wildcards.geometry,
               aspect=float(wildcards.aspect), seed=int(wildcards.seed))
    for key in ("checkpoint_interval", "progress_interval", "threads"):
        cfg.pop(key, None)  # runtime only: never a reason to re-run
    return {k: cfg[k] for k in sorted(cfg)}


def package_sources():
    """The package's source files: editing them re-runs the rules that use them."""
    here = workflow.basedir
    return sorted(glob.glob(os.path.join(here, "src", "proliferate", "**", "*.py"), recursive=True))
