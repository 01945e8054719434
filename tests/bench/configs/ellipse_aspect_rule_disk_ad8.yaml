# The ellipses' stiffness rule above a_d = 4 (ellipse_stiffness x a_d / 4, shapes.common,
# docs/model.md *Across the paper's a_d range*) on the scene it was not checked on: the
# default disk at a_d 8 (inside the criterion at the key alone, session 10). Default scene and
# window; max_chord as in config/aspect_extremes.yaml.
#   snakemake --cores all --configfile tests/bench/configs/ellipse_aspect_rule_disk_ad8.yaml
grid:
  shape: [ellipse]
  aspect: [8.0]
  geometry: [disk]
  seeds: [0]
simulation:
  t_end: 14.0
  max_chord: 4.0
analysis:
  steady_state_from: 10.0
  centre_band: 3.0
