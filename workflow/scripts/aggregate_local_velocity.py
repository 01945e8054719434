"""Thin adapter: pool the local-velocity statistics of the grid."""
import sys

sys.stderr = open(snakemake.log[0], "w")  # errors and warnings go to the rule's log

from proliferate.studies.aggregate import aggregate_local_velocity
from proliferate.io import write_dataset

write_dataset(aggregate_local_velocity(snakemake.input.stats), snakemake.output[0])
