# The paper's benchmark (ViGO, ICRA 2023, Table II), the main job: 3 environments x 7 goals x
# 20 runs = 420 trajectories per method, with people walking as in the authors' simulator.
#
# Difficulty comes from the anchor, not from results, and is the same for every method:
# - every moving obstacle walks as the authors' Gazebo plugin walked theirs: 0.5 m/s, turning
#   in place at 0.8 rad/s at every waypoint, each straight leg timed in whole seconds
#   (shared/reference/authors-worlds/README.md); runs differ in phase, and wanderers in their
#   random waypoints (crowd.yaml walks the same people at 0.5-1.5 m/s, turning at once);
# - the time limit (40 s for trajectories of 5-9 m at 1.5 m/s) leaves room for detours and
#   waiting, and the freeze timeout (3 s without a valid trajectory) matches "forced to stop";
# - the camera is the D435i model with its stereo noise on, as in a real flight.
# Methods: the paper's four, ours (vigo_plus) and ViGO with the authors' simulated detector
# (vigo_fake, what the paper's simulated ViGO row used).
name: paper
description: ViGO paper Table II benchmark (corridor, forest, hall; people walk as in the authors' simulator)
seed: 2023
runs: 20
methods: [ego, vigo_no_vision, vigo_no_rh, vigo, vigo_plus, vigo_fake]
environments: [corridor.yaml, forest.yaml, hall.yaml]
moving:                     # every person of every environment, as in the authors' simulator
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
