"""Thin adapter: stack the scene-size statistics."""
from proliferate.speed_accuracy.scene import aggregate_scene

aggregate_scene(snakemake.input.stats).to_netcdf(snakemake.output[0])
