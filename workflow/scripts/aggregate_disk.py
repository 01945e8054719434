"""Thin adapter: stack the disk statistics of the grid."""
from proliferate.statistics import aggregate_disk
from proliferate.io import write_dataset

write_dataset(aggregate_disk(snakemake.input.stats), snakemake.output[0])
