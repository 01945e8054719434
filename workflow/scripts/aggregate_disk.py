"""Thin adapter: stack the disk statistics of the grid."""
from proliferate.statistics import aggregate_disk

aggregate_disk(snakemake.input.stats).to_netcdf(snakemake.output[0])
