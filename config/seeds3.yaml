# The default grid with three seeds (issue 11: error bars between seeds for every claim):
#   snakemake --cores all --configfile config/seeds3.yaml
# Merged key by key into config/config.yaml, so only the seeds change: 3x the default
# run's cost (docs/default_run_cost.md). Session 17's two seeds: docs/claims_2seeds.md.
grid:
  seeds: [0, 1, 2]
