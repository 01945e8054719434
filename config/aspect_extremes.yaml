# The stiffness check at the ends of the paper's a_d range (issue 11 item 1: the overlap
# criterion for every a_d from 0.25 to 8). Same scenes and window as config/config.yaml;
# only the grid's aspects differ. Read results/aggregates/overlap.nc and results/claims.md.
#   snakemake --cores all --configfile config/aspect_extremes.yaml
grid:
  shape: [rod, ellipse]
  aspect: [0.25, 8.0]
  geometry: [channel, disk]
  seeds: [0]
simulation:
  t_end: 14.0
analysis:
  steady_state_from: 10.0
  centre_band: 3.0
