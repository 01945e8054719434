# The ellipses' stiffness above a_d = 4 (ellipse_stiffness x a_d / 4, shapes.common,
# docs/model.md *Across the paper's a_d range*), checked where the key alone broke the
# bound on the largest overlap: the default channel at a_d 8 (0.224 W, 22 contacts beyond
# 0.1 W; config/aspect_extremes.yaml). Default scene and window; max_chord as there.
#   snakemake --cores all --configfile tests/bench/configs/ellipse_aspect_rule.yaml
grid:
  shape: [ellipse]
  aspect: [8.0]
  geometry: [channel]
  seeds: [0]
simulation:
  t_end: 14.0
  max_chord: 4.0
analysis:
  steady_state_from: 10.0
  centre_band: 3.0
