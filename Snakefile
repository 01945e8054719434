# proliferate: from config to trajectories, statistics, aggregates, figures and the claims report.
from snakemake.utils import min_version

min_version("8.0")


configfile: "config/config.yaml"


include: "workflow/rules/common.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/analyse.smk"
include: "workflow/rules/figures.smk"
include: "workflow/rules/claims.smk"
include: "workflow/rules/speed_accuracy.smk"


rule all:
    input:
        all_trajectories(),
        all_figures(),
        "results/claims.md",
    default_target: True
