"""Thin adapter: stack the channel statistics of the grid."""
from proliferate.statistics import aggregate_channel
from proliferate.io import write_dataset

write_dataset(aggregate_channel(snakemake.input.stats), snakemake.output[0])
