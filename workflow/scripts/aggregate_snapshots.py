"""Thin adapter: last frames of the snapshot runs in one file."""
import sys

sys.stderr = open(snakemake.log[0], "w")  # errors and warnings go to the rule's log

from proliferate.studies.aggregate import aggregate_snapshots
from proliferate.io import write_dataset

write_dataset(aggregate_snapshots(snakemake.input.runs), snakemake.output[0])
