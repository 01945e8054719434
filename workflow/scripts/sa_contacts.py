"""Thin adapter: ellipse solvers, failure rate against time per pair."""
import sys

sys.stderr = open(snakemake.log[0], "w")  # errors and warnings go to the rule's log

from proliferate.speed_accuracy.contacts import contact_study
from proliferate.io import write_dataset

s = snakemake.params.study
write_dataset(contact_study(n_cases=s["cases"], seed=s["seed"]), snakemake.output[0])
