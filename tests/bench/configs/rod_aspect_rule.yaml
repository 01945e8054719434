# The rods' stiffness above a_d = 4 (rod_stiffness x sqrt(a_d / 4), docs/model.md,
# *Stiffness*), checked where it acts: a_d 8, where the key alone gave a median overlap of
# 2.3% W in the default channel (config/aspect_extremes.yaml), and a_d 6, which the rule
# was not derived from (predicted: about 1.9% W). Default scenes and window.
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
