# The default grid with three seeds (issue 11: error bars between seeds for every claim):
#   snakemake --cores all --configfile config/seeds3.yaml
# Merged key by key into config/config.yaml, so only the seeds change. About 3x the
# default run's cost (docs/default_run_cost.md); the report it writes is docs/claims_3seeds.md.
grid:
  seeds: [0, 1, 2]
