# The robot's own configuration: the executor and the drives (delta-simrobot, or a drive bridge)
# load it at start (--robot FILE, default this file). Requests never change it: the executor
# refuses a request whose geometry differs and checks every trajectory against
# min(request limits, these limits); the drives refuse any setpoint outside these numbers.
# Strict YAML; every field required; unknown keys are errors. Angles in degrees.

geometry:            # [m], docs/design.md §3
  r: 0.200           # static platform radius
  r_t: 0.050         # moving platform radius
  L1: 0.500          # driving arm
  L2: 1.000          # parallelogram (lower arm)

limits:              # per joint: one number for all joints or [j1, j2, j3]
  velocity_deg_s: 600
  acceleration_deg_s2: 2000
  jerk_deg_s3: 15000

joint_range_deg: [-30, 100]   # every joint angle stays in [min, max] (q positive downwards)

drive:
  executor: executor           # participant name of the one executor the drives follow
  jump_deg: 0.5                # largest step from the robot's position to a new execution's first setpoint
  rate_tolerance: 0.05         # a setpoint may imply a rate up to limit x (1 + this) (sampling)
