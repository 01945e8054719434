"""Thin adapter: the claims report from the aggregates."""
import sys

sys.stderr = open(snakemake.log[0], "w")  # errors and warnings go to the rule's log

from proliferate.claims import load, report_markdown

g = snakemake.params.grid
note = (f"Grid: {', '.join(g['shape'])}; a_d = {', '.join(f'{a:g}' for a in g['aspect'])}; "
        f"{', '.join(g['geometry'])}; seeds {', '.join(str(s) for s in g['seeds'])}.")
with open(snakemake.output[0], "w") as fh:
    fh.write(report_markdown(load(dict(snakemake.input.items())), grid_note=note))
