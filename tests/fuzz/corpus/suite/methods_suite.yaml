# Suite for the method tests: every method on a static course and one crossing person.
name: methods
seed: 11
runs: 1
methods: [ego, vigo_no_vision, vigo_no_rh, vigo]
environments: [pillars_env.yaml, crossing_env.yaml]
camera: {noise: d435i}
episode: {time_limit: 30, freeze_timeout: 3, goal_tolerance: 0.5}
