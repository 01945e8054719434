"""Thin adapter: per-run packing statistics."""
import sys

sys.stderr = open(snakemake.log[0], "w")  # errors and warnings go to the rule's log

from proliferate.statistics import packing_statistics
from proliferate.io import write_dataset

write_dataset(packing_statistics(snakemake.input.traj, snakemake.params.analysis["steady_state_from"]), snakemake.output[0])
