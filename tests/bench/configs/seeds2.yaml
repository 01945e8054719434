# The default grid with seeds 0 and 1: session 17's first look at the spread between
# seeds (docs/claims_2seeds.md), run where config/seeds3.yaml did not fit the session.
#   snakemake --cores all --configfile tests/bench/configs/seeds2.yaml
grid:
  seeds: [0, 1]
