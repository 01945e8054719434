"""Thin adapter: Figure 3 from the disk and snapshot aggregates."""
import sys

sys.stderr = open(snakemake.log[0], "w")  # errors and warnings go to the rule's log

import os

from proliferate.plots import figure3

stem = snakemake.output[0][: -len(".png")]
os.makedirs(os.path.dirname(stem), exist_ok=True)
figure3(snakemake.input.disk, snakemake.input.snapshots, stem)
