name: test_speed
suite: noisy_suite.yaml
methods: [straight]
runs: 1
parameter: obstacle_speed
values: [0.5, 1.5]
