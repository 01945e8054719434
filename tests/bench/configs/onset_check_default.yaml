# Whole-run check of the ellipse onset ramp with RKC against the default model and
# stepping (docs/speed_accuracy.md section 7): the default channel, ellipses a_d = 2,
# three seeds, the default reproduction's window.  Run in a checkout with
#   snakemake --cores 1 --configfile tests/bench/configs/onset_check_default.yaml
# and compare the two result folders with
#   python -m proliferate.studies.compare DEFAULT/results RAMP/results --shape ellipse
grid:
  shape: [ellipse]
  aspect: [2.0]
  geometry: [channel]
  seeds: [0, 1, 2]
simulation:
  t_end: 14.0
  threads: 1
analysis:
  steady_state_from: 10.0
  centre_band: 3.0
