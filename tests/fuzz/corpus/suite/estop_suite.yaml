# Suite for EGO's emergency-stop test (tests/bench/test_ego_emergency.cpp): the dynamic vehicle
# (SE(3) controller) flies one short lane; in `estop` a box steps into it in front of the drone,
# in `estop_clear` the same box stays behind the wall.
name: estop
seed: 5
runs: 1
methods: [ego]
environments: [estop_env.yaml, estop_clear_env.yaml]
camera: {noise: d435i}
episode: {time_limit: 12, freeze_timeout: 3, goal_tolerance: 0.5, vehicle: dynamic}
