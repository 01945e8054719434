"""Thin adapter: pool the local-velocity statistics of the grid."""
from proliferate.statistics import aggregate_local_velocity

aggregate_local_velocity(snakemake.input.stats).to_netcdf(snakemake.output[0])
