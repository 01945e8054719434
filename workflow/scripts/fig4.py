"""Thin adapter: Figure 4 from the packing and channel aggregates."""
import sys

sys.stderr = open(snakemake.log[0], "w")  # errors and warnings go to the rule's log

import os

from proliferate.plots import figure4

stem = snakemake.output[0][: -len(".png")]
os.makedirs(os.path.dirname(stem), exist_ok=True)
figure4(snakemake.input.packing, snakemake.input.channel, stem)
