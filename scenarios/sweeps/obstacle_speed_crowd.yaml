# How success falls with the people's walking speed on the hard suite: every moving obstacle
# of crowd.yaml (people turning at once) walks at the given speed instead of 0.5-1.5 m/s.
# Runs 0-4 of every trajectory: 105 per method and value (the CI suite's sweep has 21).
name: obstacle_speed_crowd
description: success rate against the moving obstacles' speed (crowd suite, runs 0-4)
suite: ../crowd.yaml
runs: 5
methods: [ego, vigo, vigo_plus]
parameter: obstacle_speed
values: [0.5, 1.0, 1.5, 2.0]
