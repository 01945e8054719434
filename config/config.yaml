# Default reproduction: laptop scale (2 cores, under an hour). See README.md.
grid:
  shape: [rod, ellipse]
  aspect: [0.5, 1.0, 2.0, 4.0]
  geometry: [channel, disk]
  seeds: [0]
# Any key of `proliferate params` (defaults apply to the rest).
simulation:
  t_end: 12.0
