"""Thin adapter: pool the packing statistics of the grid."""
from proliferate.statistics import aggregate_packing
from proliferate.io import write_dataset

write_dataset(aggregate_packing(snakemake.input.stats), snakemake.output[0])
