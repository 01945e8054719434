"""Thin adapter: last frames of the snapshot runs in one file."""
from proliferate.statistics import aggregate_snapshots

aggregate_snapshots(snakemake.input.runs).to_netcdf(snakemake.output[0])
