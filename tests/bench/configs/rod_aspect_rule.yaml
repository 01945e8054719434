# The rods' stiffness above a_d = 4 (rod_stiffness x a_d / 4, shapes.common,
# docs/model.md *Across the paper's a_d range*), checked where it acts: a_d 8, where the key
# alone gave a median overlap of 2.3% W in the default channel and sqrt(a_d / 4) still 2.04%
# (config/aspect_extremes.yaml), and a_d 6. Default scenes and window.
#   snakemake --cores all --configfile tests/bench/configs/rod_aspect_rule.yaml
grid:
  shape: [rod]
  aspect: [6.0, 8.0]
  geometry: [channel, disk]
  seeds: [0]
simulation:
  t_end: 14.0
analysis:
  steady_state_from: 10.0
  centre_band: 3.0
