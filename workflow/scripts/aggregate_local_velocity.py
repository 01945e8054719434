"""Thin adapter: pool the local-velocity statistics of the grid."""
from proliferate.statistics import aggregate_local_velocity
from proliferate.io import write_dataset

write_dataset(aggregate_local_velocity(snakemake.input.stats), snakemake.output[0])
