name: noisy
seed: 7
runs: 2
methods: [straight]
environments: [course_env.yaml]
camera: {noise: d435i}
episode: {time_limit: 20, freeze_timeout: 2, goal_tolerance: 0.5}
