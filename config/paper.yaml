# The full sweep, for a cluster: snakemake --profile profiles/slurm --configfile config/paper.yaml
# The paper gives no domain sizes; these are ours, chosen so that a 15 x 15 packing box
# fits many times and the disk is several correlation lengths across (docs/model.md).
# 2 shapes x 15 a_d x 2 geometries x 5 seeds = 300 runs. Cost per run at this scale:
# an a_d = 4 ellipse run needs more than 10 h of one core with Euler (the rate measured in
# segments at ellipse_stiffness 450, docs/paper_scale.md; about 1.2x more at today's 550); rods cost several times less (docs/default_run_cost.md
# for the default scale). Above a_d = 4 both keys are scaled by a_d / 4 (proliferate.stiffness):
# at the default scale that made an a_d = 8 ellipse run 2.3x and a rod run 1.2x dearer
# (docs/aspect_extremes_overlap.md).
grid:
  shape: [rod, ellipse]
  # 1/3 and 2/3 to float precision: the reciprocals of 3 and 1.5 that the paper compares
  aspect: [0.25, 0.3333333333333333, 0.5, 0.6666666666666666, 0.8, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0]
  geometry: [channel, disk]
  seeds: [0, 1, 2, 3, 4]
simulation:
  # Window measured at this scale on one scene (session 23, docs/paper_window_rods.md,
  # tests/bench/paper_window.py): rods of a_d 2 in this channel filled by t = 10 (~2,950
  # rods; estimate ln(4000/6)/Lambda = 9.5, Lambda = 0.684) and were steady from t = 10
  # to the end, with Q_yy and the stress anisotropy the same from 10 as from 14 (the table
  # there). Rods of a_d 2 in this disk (area 7854, ~5,750 rods) were steady from t = 10
  # too (session 24, same file), with v_dev and the global order the same from 10 as from
  # 14. Ellipses of a_d 2 in this channel (sessions 26-27, docs/paper_window_ellipses.md,
  # partial to t = 17.3) hold a flat count from t = 10 (~3,140), and their windows ending at
  # 12 and 14 are within the settling rule of (14, 16], Q_yy 0.49 throughout; no ellipse run
  # at this scale is complete yet. Statistics from 12 keep the 2 time units of margin that the default
  # scale keeps (docs/speed_accuracy.md, "Where a run becomes steady"), and the claims
  # report marks a run whose window drifts.
  t_end: 22.0
  # central pressure ~11x (channel) and ~5.6x (disk) the default channel's: contacts
  # stiffened by the same factor keep the overlaps as small (proliferate.stiffness)
  stiffness_scaling: central_pressure
  # a stop on the chord, not the depth: the ellipse disk at a_d = 8 reached a 2.06 W chord
  # at t = 7.9 of the default scale (the default stop is 2 W), with every contact of its
  # statistics window inside the overlap criterion (config/aspect_extremes.yaml, docs/model.md)
  max_chord: 4.0
  channel_width: 40.0
  channel_length: 100.0
  disk_radius: 50.0
analysis:
  steady_state_from: 12.0  # measured on the rods at a_d 2, channel and disk (both steady from 10), plus 2 (comment above)
  centre_band: 6.0
animation:
  every: 4
