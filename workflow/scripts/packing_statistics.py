"""Thin adapter: per-run packing statistics."""
from proliferate.statistics import packing_statistics

packing_statistics(snakemake.input.traj, snakemake.params.analysis["steady_state_from"]).to_netcdf(snakemake.output[0])
