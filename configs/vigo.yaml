# Method "vigo": ViGO (Xu et al., ICRA 2023) with the vision-aided dynamic map.
# The ablations (vigo_no_vision.yaml, vigo_no_rh.yaml) start from this file (`base: vigo`).
# Perception parameters shared by every method are in perception.yaml; a method overrides
# only what it changes (here: the mode).
description: ViGO, full method (vision-aided dynamic map + receding-horizon distance field)
perception:
  mode: vision
planner:
  type: vigo

  # Shared by every method.
  limits:
    v_max: 1.5   # m/s
    a_max: 2.0   # m/s^2

  navigation:
    replan_period_s: 0.1          # 10 Hz of simulated time (plus at once on collision)
    max_path_length_m: 7.0        # local goal at most this far along the way to the goal
    flight_height_m: 1.0
    cruise_speed_mps: 1.4         # speed of the straight initial path (near v_max)
    profile_acceleration_mps2: 1.8  # speeds up from the current velocity at ~a_max
    knot_interval_s: 0.2          # B-spline knot interval (control points ~0.25 m apart)
    min_path_samples: 5
    min_plan_distance_m: 0.05     # at the goal and at rest: hover
    max_tracking_error_m: 0.5     # beyond: restart from odometry instead of the trajectory
    yaw_rate_max_radps: 1.5
    yaw_step_s: 0.02
    yaw_min_speed_mps: 0.2
    trajectory_sample_step_s: 0.05
    # Ours, not in the paper (see vigo_planner.h): on failure, escape out of the predicted
    # cones instead of holding in a person's way.
    escape_directions: 12
    escape_distance_m: 1.5
    escape_attempts: 3
    # Ours: escape only within this angle of the heading. The camera sees +-40 deg; a person
    # behind the drone is not in the obstacle list, so a candidate behind only looks clear
    # (vigo_gt corridor run 2 goal 5: backed blind into a person walking up from behind).
    escape_max_bearing_deg: 100
    # Ours (the released code has no track memory; its simulation fake detector sees +-90 deg):
    # a person who left the camera's view stays an obstacle for this long, coasting at its
    # last velocity. Without it, people who leave the view beside the drone while it dodges or
    # overtakes them are forgotten and the next plan goes through them (4 of the 10 vigo_gt
    # collisions of runs 0-3). Runs 0-3, with escape_max_bearing_deg 100: memory 0 / 1.5 / 3 s
    # gave vigo 11 / 12 / 9 and vigo_gt 7 / 7 / 6 collisions of 84 (12 and 10 before both).
    obstacle_memory_s: 3.0
    yaw_to_goal: false            # true: face the goal as the released code (measured: worse)
    # Ours (see vigo_planner.h): when the straight initial path ends in static collision,
    # plan once more from an A* path to the local goal (released ICRA-era code: RRT + min-snap).
    fallback_path: astar          # astar | none
    fallback_clearance_m: 0.3     # room the fallback path keeps from the inflation, if it can

  optimizer:
    weight_control: 100.0
    weight_smooth: 1.0e-2         # C_smooth is in physical units (jerk^2, m^2/s^6)
    weight_static: 5.0
    weight_dynamic: 100.0
    inflate_factor: 1.5           # lambda of Alg. 1
    max_reguide_iterations: 8
    lbfgs_memory: 16
    lbfgs_max_iterations: 100
    lbfgs_epsilon: 0.01
    lbfgs_past: 3
    lbfgs_delta: 1.0e-3
    lbfgs_max_linesearch: 40
    static_safe_distance_m: 0.5   # d_safe of C_static
    plan_in_z: false
    static_check_step_fraction: 0.5
    feasibility_check_step_s: 0.05
    time_refine_iterations: 1     # re-solves at the scaled knot interval (start re-anchored)
    time_refine_tolerance: 0.05
    control_limit_ratio: 0.95     # C_control on |V|, |A| beyond 0.95 v_max / a_max (convex hull)

  dynamic_cost:
    enabled: true                 # false: "ViGO w/o vision"
    use_prediction: true          # false: circle at the current position only ("ViGO w/o RH")
    prediction_horizon_s: 2.0     # apex of the receding-horizon cone: O_0 + T v
    safety_distance_m: 0.8        # safe radius r = obstacle half-diagonal + this
    vertical_margin_m: 0.5
    check: predicted              # predicted: trajectory at t vs prediction at t; current: vs now
    check_horizon_s: 1.5
    collision_margin_m: 0.45      # check radius = obstacle half-diagonal + this
    check_step_s: 0.05

  guide_points:
    max_nodes: 20000
    max_iterations: 20000
    search_margin_m: 3.0
    min_height_m: 0.3
    max_height_m: 2.5
