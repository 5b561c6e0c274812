# The standard cycle (25 mm up, 305 mm across, 25 mm down) as a pick request, under a faster set
# of joint limits than the paper's Table 6: 5x the velocity, 10x the acceleration and 50x the jerk
# (3000 deg/s, 20 000 deg/s^2, 750 000 deg/s^3, the order of a servo-driven industrial Delta).
# `deltactl plan --task standard-cycle` is the same task under Table 6's limits. The key points are
# generated from the pick: block (docs/design.md §3 "Pick requests and path constraints").

geometry:            # [m], the paper's
  r: 0.200
  r_t: 0.050
  L1: 0.500
  L2: 1.000

pick:
  pick_m: [0.0, 0.1525, -1.25]    # [m]
  place_m: [0.0, -0.1525, -1.25]  # [m]
  lift_m: 0.025                   # vertical depart height [m]
  lower_m: 0.025                  # vertical approach height [m]
  clearance_m: 0.025              # transfer height above the higher station [m]
  dwell_pick_s: 0                 # full cycle: dwell at the pick [s]
  dwell_place_s: 0                # full cycle: dwell at the place [s]

path_constraints:                 # optional; these are the defaults
  lateral_tolerance_m: 0.001      # depart/approach: distance from the vertical [m]
  floor_tolerance_m: 0            # how far below the lower station plane [m]
  workspace_margin_m: 0.005       # reach margin of every arm [m]
  # swing_max_deg, bend_min_deg, bend_max_deg: default from the geometry (asin(L1/L2), 10, 170)

limits:
  velocity_deg_s: 3000
  acceleration_deg_s2: 20000
  jerk_deg_s3: 750000

intervals:
  min_factor: 0.3
  max_factor: 2.0

objective:
  mode: weighted
  time_weight: 0.5
  jerk_weight: 0.5

optimizer:
  algorithm: iboa
  population: 50
  iterations: 50
  seed: 1

sampling:
  grid_per_span: 8
  dense_step_s: 0.0001
  grid_margin: 0.001
