# The ramped variant of onset_check_default.yaml (same grid, seeds and window): the chord
# law ramped below a chord of 0.1 W, with RKC at a fixed 1e-3 step (docs/speed_accuracy.md
# section 7).  Run in another checkout with
#   snakemake --cores 1 --configfile tests/bench/configs/onset_check_ramp.yaml
grid:
  shape: [ellipse]
  aspect: [2.0]
  geometry: [channel]
  seeds: [0, 1, 2]
simulation:
  t_end: 14.0
  threads: 1
  ellipse_onset_chord: 0.1
  integrator: rkc
  step_control: fixed
  dt_fixed: 0.001
analysis:
  steady_state_from: 10.0
  centre_band: 3.0
