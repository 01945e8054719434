"""Thin adapter: the speed/accuracy charts."""
import sys

sys.stderr = open(snakemake.log[0], "w")  # errors and warnings go to the rule's log

from proliferate.speed_accuracy import plots

stems = {name: path[: -len(".png")] for name, path in zip(("integrators", "stiffness", "contacts", "scaling", "scene"),
                                                          snakemake.output[0::2])}
plots.integrator_figure(snakemake.input.integrators, stems["integrators"])
plots.stiffness_figure(snakemake.input.integrators, stems["stiffness"])
plots.contacts_figure(snakemake.input.contacts, stems["contacts"])
plots.scaling_figure(snakemake.input.scaling, stems["scaling"])
plots.scene_figure(snakemake.input.scene, stems["scene"])
