"""Thin adapter: stack the channel statistics of the grid."""
import sys

sys.stderr = open(snakemake.log[0], "w")  # errors and warnings go to the rule's log

from proliferate.studies.aggregate import aggregate_channel
from proliferate.io import write_dataset

write_dataset(aggregate_channel(snakemake.input.stats), snakemake.output[0])
