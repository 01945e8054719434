"""Thin adapter: ellipse solvers, failure rate against time per pair."""
import sys

sys.stderr = open(snakemake.log[0], "w")  # errors and warnings go to the rule's log

import os

# the solver study judges by the test oracles (mpmath reference), which live under tests/
sys.path.insert(0, os.path.join(snakemake.scriptdir, "..", "..", "tests"))
from oracles.solver_study import contact_study  # noqa: E402

from proliferate.io import write_dataset  # noqa: E402

s = snakemake.params.study
write_dataset(contact_study(n_cases=s["cases"], seed=s["seed"]), snakemake.output[0])
