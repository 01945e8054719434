"""Thin adapter: Figure 5 from the local-velocity aggregate."""
import sys

sys.stderr = open(snakemake.log[0], "w")  # errors and warnings go to the rule's log

import os

from proliferate.plots import figure5

stem = snakemake.output[0][: -len(".png")]
os.makedirs(os.path.dirname(stem), exist_ok=True)
figure5(snakemake.input.local_velocity, stem)
