# Three of the authors' own Gazebo worlds (github.com/Zhefan-Xu/uav_simulator) translated as
# data: corridor_dynamic_9, floorplan1_dynamic_6 and floorplan2_dynamic_5 (scenarios/authors/;
# each file's header names its source path and commit and says how it was translated).
# 3 environments x 7 goals x 20 runs = 420 trajectories per method.
#
# The people walk as the authors' obstacle plugin walked them: 0.5 m/s, turning in place at
# 0.8 rad/s at every waypoint, each straight leg timed in whole seconds; this is in the
# environment files themselves, so this suite needs no `moving:` override. Their phase is drawn
# per run from the suite seed. One difference is kept on purpose: in Gazebo a person's only
# collision was a foot plate (the drone flew through its body mesh unharmed); ours are
# 0.5 x 0.5 x 1.8 m boxes that end the episode on contact, as in the other suites.
# The goals were chosen once from the geometry (see each file); camera and episode settings are
# those of the paper suite.
name: authors
description: the authors' Gazebo worlds corridor_dynamic_9, floorplan1_dynamic_6, floorplan2_dynamic_5
seed: 2023
runs: 20
methods: [ego, vigo_no_vision, vigo_no_rh, vigo, vigo_plus, vigo_fake]
environments: [authors/corridor_dynamic_9.yaml, authors/floorplan1_dynamic_6.yaml, authors/floorplan2_dynamic_5.yaml]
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
