# Small suite for tests: noise off unless a test turns it on.
name: tiny
seed: 7
runs: 2
methods: [straight]
environments: [wall_env.yaml, box_env.yaml, course_env.yaml]
camera: {noise: none}
episode: {time_limit: 20, freeze_timeout: 2, goal_tolerance: 0.5}
