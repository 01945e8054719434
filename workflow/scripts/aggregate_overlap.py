"""Thin adapter: the overlap statistics of the grid; the runs outside the stiffness
criterion are named in the log and in the aggregate's ``flagged`` attribute."""
import sys

sys.stderr = open(snakemake.log[0], "w")  # errors and warnings go to the rule's log

from proliferate.io import write_dataset
from proliferate.studies.aggregate import aggregate_overlap

ds = aggregate_overlap(snakemake.input.stats)
if ds.attrs["flagged"]:
    print(f"runs outside the overlap criterion: {ds.attrs['flagged']}", file=sys.stderr)
write_dataset(ds, snakemake.output[0])
