# The paper's task as the planning service plans it by default: the key points, limits and box
# of deploy/config/paper.yaml, with the default formulation (shape-scale) and algorithm (iboa+) at
# the default budget (docs/algorithms.md "Task suite": quality against evaluations).
# Every field is required (except formulation, default shape-scale; optimizer.algorithm, default
# iboa+; objective.max_duration_s, required with mode min-jerk) and
# unknown keys are errors. SI lengths; limits in degrees as in the paper.

geometry:            # [m]
  r: 0.200           # static platform radius
  r_t: 0.050         # moving platform radius
  L1: 0.500          # driving arm
  L2: 1.000          # parallelogram (lower arm)

key_points:          # Table 5, [x, y, z] [m]; the first and last stay fixed
  - [-0.02,  0.30, -1.25]
  - [-0.02,  0.30, -1.20]
  - [-0.02,  0.12, -1.15]
  - [-0.02, -0.12, -1.15]
  - [-0.02, -0.30, -1.20]
  - [-0.02, -0.30, -1.25]

limits:              # Table 6, per joint: one number for all joints or [j1, j2, j3]
  velocity_deg_s: 600
  acceleration_deg_s2: 2000
  jerk_deg_s3: 15000

offset_box_m: [0.0, 0.05, 0.05]   # half-width of each intermediate key point's box (x, y, z) [m]

intervals:           # bounds of each h_i as factors of the baseline's h_i
  min_factor: 0.3
  max_factor: 2.0

# shape-scale: interval ratios and offsets, the objective's optimal time scale in closed form.
formulation: shape-scale

objective:
  mode: weighted     # weighted (Eq. 5) | min-jerk (minimize kappa2 with duration <= max_duration_s)
                     # | min-time (the shortest feasible duration)
  time_weight: 0.5
  jerk_weight: 0.5
  # max_duration_s: 0.6   # [s], required with mode: min-jerk

optimizer:
  algorithm: iboa+   # none | iboa | iboa+ | boa | hpsoboa | woa | ga | pso | cmaes
  population: 50
  iterations: 22     # the default budget: docs/algorithms.md, "Quality against evaluations"
  seed: 1

sampling:
  grid_per_span: 8       # search grid: Gauss-Lobatto intervals per knot span
  dense_step_s: 0.0001   # dense verification spacing [s], <= 0.0001
  grid_margin: 0.001     # the search grid checks against limits x (1 - grid_margin)
