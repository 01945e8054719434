# Default reproduction: laptop scale, 2 cores: 67 minutes on session 21's machine (ellipse_stiffness
# 550); at 450, 38 on session 19's and 75 on session 20's (the 4-a_d grid of before: 23 on session
# 19's, 62 to 82 on earlier machines; docs/default_run_cost.md). See README.md.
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
