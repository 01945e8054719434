"""Thin adapter: stack the channel statistics of the grid."""
from proliferate.statistics import aggregate_channel

aggregate_channel(snakemake.input.stats).to_netcdf(snakemake.output[0])
