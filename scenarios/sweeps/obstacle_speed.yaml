# How success falls with the people's walking speed: every moving obstacle walks at the
# given speed (the suite's per-run speed ranges are replaced). One run of every trajectory.
name: obstacle_speed
description: success rate against the moving obstacles' speed
suite: ../ci.yaml
methods: [ego, vigo, vigo_plus]
parameter: obstacle_speed
values: [0.5, 1.0, 1.5, 2.0]
