# Default reproduction: laptop scale, 2 cores: 51 minutes in a fresh clone on session 27's machine
# (60 on session 26's before the serial twins' speed-up; machines of this kind differ by up to 2x:
# docs/default_run_cost.md). See README.md.
grid:
  shape: [rod, ellipse]
  aspect: [0.5, 0.75, 1.0, 1.25, 1.5, 2.0, 3.0, 4.0]  # both sides of 4/3 (issue 11)
  geometry: [channel, disk]
  seeds: [0]
# Any key of `proliferate params` (defaults apply to the rest).
simulation:
  t_end: 14.0             # scene-size study: a 20-wide channel is steady from t ~ 10
analysis:
  steady_state_from: 10.0 # frames from this time on enter the statistics
  centre_band: 3.0        # half-width of the channel's central band
animation:
  every: 2                # every second frame (0.2 apart): a 2 MB GIF per run
  runs:                   # microdomains of prolate rods; an oblate ellipse disk
    - {shape: rod, geometry: channel, aspect: 4.0, seed: 0}
    - {shape: ellipse, geometry: disk, aspect: 0.5, seed: 0}
