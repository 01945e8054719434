"""Thin adapter: pool the packing statistics of the grid."""
from proliferate.statistics import aggregate_packing

aggregate_packing(snakemake.input.stats).to_netcdf(snakemake.output[0])
