# Suite for the failure-facts tests: the straight-line follower meets one person crossing its
# line in view (crossing_env.yaml) and a wall across its line (course_env.yaml, goal 1). Noise off: the facts are exact.
name: failures
seed: 7
runs: 4
methods: [straight]
environments: [crossing_env.yaml, course_env.yaml]
camera: {noise: none}
episode: {time_limit: 12, freeze_timeout: 2, goal_tolerance: 0.5}
