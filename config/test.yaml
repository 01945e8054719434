# Tiny, for CI: a few minutes.
grid:
  shape: [rod, ellipse]
  aspect: [1.0, 3.0]
  geometry: [channel, disk]
  seeds: [0]
simulation:
  t_end: 1.5
  channel_width: 12.0
  channel_length: 12.0
  disk_radius: 6.0
analysis:
  steady_state_from: 1.0
  centre_band: 2.0
  local_velocity_neighbours: 4  # these runs end with about 13 particles
# The speed/accuracy target shrunk to a smoke run (snakemake speed_accuracy --configfile
# config/test.yaml): every study and chart, tiny scenes.
speed_accuracy:
  integrators: {channel_width: 10.0, channel_length: 10.0, t_start: 2.0, duration: 0.1,
                dx_max: [0.02, 0.01], dt_fixed: [2.5e-4, 1.25e-4], rkc_dt_fixed: [2e-3, 1e-3],
                linear_implicit_step_error: [1e-2], stiffness_factors: [0.5, 1.0, 2.0]}
  contacts: {cases: 5}
  scaling: {sizes: [1000, 3000]}
  scene: {widths: [10.0, 12.0], disk_radii: [6.0, 8.0], t_end: 3.0, window_ends: [2.5, 3.0], span: 1.0, band: 2.0}
