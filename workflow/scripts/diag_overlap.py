"""Thin adapter: the overlap diagnostics figure from the overlap aggregate."""
import sys

sys.stderr = open(snakemake.log[0], "w")  # errors and warnings go to the rule's log

import os

from proliferate.plots import overlap_figure

stem = snakemake.output[0][: -len(".png")]
os.makedirs(os.path.dirname(stem), exist_ok=True)
overlap_figure(snakemake.input.overlap, stem)
