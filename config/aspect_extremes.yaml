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
  # The default max_chord (2 W) stopped the ellipse disk at a_d 8 at t = 7.88 (a chord of
  # 2.06 W): a stop on the chord, which grows with the flank a contact lies along, not on
  # the depth the criterion bounds. Raised here so that the run's overlap statistics
  # (depths) say whether its contacts are valid.
  max_chord: 4.0
analysis:
  steady_state_from: 10.0
  centre_band: 3.0
