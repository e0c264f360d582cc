# The CI regression suite: run 0 of the paper suite (same seed, same environments, same
# settings, people walking as in the authors' simulator), i.e. 21 trajectories per method,
# 126 episodes for the six methods. A few minutes on 2 cores.
# Its committed baseline is results/ci_baseline.json; the test suite runs
#   vigo bench scenarios/ci.yaml --check results/ci_baseline.json
name: ci
description: run 0 of the paper suite, for CI regression of success rates
seed: 2023
runs: 1
methods: [ego, vigo_no_vision, vigo_no_rh, vigo, vigo_plus, vigo_fake]
environments: [corridor.yaml, forest.yaml, hall.yaml]
moving:                     # as in paper.yaml
  speed: 0.5
  turn_rate_rad_s: 0.8
  leg_timing: whole_seconds
camera:
  width: 640
  height: 480
  fx: 386.2
  rate_hz: 30
  min_range: 0.2
  max_range: 10.0
  noise: d435i
  baseline: 0.05
  subpixel: 0.08
episode:
  time_limit: 40
  freeze_timeout: 3
  goal_tolerance: 0.5
  vehicle: dynamic
  physics_hz: 500
  odometry_hz: 100
