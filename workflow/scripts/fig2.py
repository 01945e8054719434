"""Thin adapter: Figure 2 from the channel aggregate."""
import sys

sys.stderr = open(snakemake.log[0], "w")  # errors and warnings go to the rule's log

import os

from proliferate.plots import figure2

stem = snakemake.output[0][: -len(".png")]
os.makedirs(os.path.dirname(stem), exist_ok=True)
figure2(snakemake.input.channel, stem)
