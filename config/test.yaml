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
