# The hard benchmark: the paper suite's worlds (corridor, forest, hall) with faster people.
# Every person walks at the speed its environment file gives (0.5-1.5 m/s, drawn per run) and
# turns at once at its waypoints (no `moving:` override here), where the paper suite walks them
# as in the authors' simulator (0.5 m/s, turning in place at 0.8 rad/s). 3 environments x 7
# goals x 20 runs = 420 trajectories per method.
#
# Difficulty is chosen once for all methods and never tuned per method:
# - people walk at 0.5-1.5 m/s (DESIGN.md: people-sized obstacles at walking speed; the paper's
#   physical tests had people at about 1 m/s, the authors' simulator used 0.5 m/s); speed and
#   phase are drawn per run from the suite seed;
# - the time limit (40 s for trajectories of 5-9 m at 1.5 m/s) leaves room for detours and
#   waiting, and the freeze timeout (3 s without a valid trajectory) matches "forced to stop";
# - the camera is the D435i model with its stereo noise on, as in a real flight.
name: crowd
description: the paper's worlds with people at 0.5-1.5 m/s turning at once (the hard benchmark)
seed: 2023
runs: 20
methods: [ego, vigo_no_vision, vigo_no_rh, vigo, vigo_plus, vigo_fake]
environments: [corridor.yaml, forest.yaml, hall.yaml]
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
