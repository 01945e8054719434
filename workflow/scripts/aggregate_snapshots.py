"""Thin adapter: last frames of the snapshot runs in one file."""
from proliferate.statistics import aggregate_snapshots
from proliferate.io import write_dataset

write_dataset(aggregate_snapshots(snakemake.input.runs), snakemake.output[0])
