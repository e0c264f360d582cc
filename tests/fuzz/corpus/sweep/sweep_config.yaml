name: test_config
suite: tiny_suite.yaml
methods: [straight]
runs: 1
parameter: config
key: planner.cruise_speed
values: [0.8, 1.6]
