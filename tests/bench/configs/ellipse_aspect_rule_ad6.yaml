# The ellipses' stiffness rule above a_d = 4 (ellipse_stiffness x a_d / 4, shapes.common,
# docs/model.md *Across the paper's a_d range*) between the points it was set from: the
# default channel at a_d 6, where no run existed before session 14. Default scene and
# window; max_chord as in config/aspect_extremes.yaml.
#   snakemake --cores all --configfile tests/bench/configs/ellipse_aspect_rule_ad6.yaml
grid:
  shape: [ellipse]
  aspect: [6.0]
  geometry: [channel]
  seeds: [0]
simulation:
  t_end: 14.0
  max_chord: 4.0
analysis:
  steady_state_from: 10.0
  centre_band: 3.0
