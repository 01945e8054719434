"""Thin adapter: per-run packing statistics."""
from proliferate.statistics import packing_statistics
from proliferate.io import write_dataset

write_dataset(packing_statistics(snakemake.input.traj, snakemake.params.analysis["steady_state_from"]), snakemake.output[0])
