# ViGO's receding-horizon distance field: how far ahead the prediction cone reaches (its apex
# is the obstacle position + horizon x velocity). Any method config key can be swept this way.
name: prediction_horizon
description: ViGO success rate against the prediction horizon of the distance field
suite: ../ci.yaml
methods: [vigo]
parameter: config
key: planner.dynamic_cost.prediction_horizon_s
values: [0.5, 1.0, 2.0, 3.0]
