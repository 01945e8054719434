"""Thin adapter: Figure 1 from the snapshot aggregate."""
import sys

sys.stderr = open(snakemake.log[0], "w")  # errors and warnings go to the rule's log

import os

from proliferate.plots import figure1

stem = snakemake.output[0][: -len(".png")]
os.makedirs(os.path.dirname(stem), exist_ok=True)
figure1(snakemake.input.snapshots, stem)
