# EGO-Planner (Zhou et al., RA-L 2021), the paper's main baseline: an EGO-style local
# planner on our simulator, camera, occupancy map and vehicle. Values are EGO-Planner's
# released defaults (shared/reference/ego-planner-notes.md; launch names in brackets) unless
# marked "ADAPTED", which says which default changed and why.
# Map inflation: ADAPTED. EGO inflates by obstacles_inflation 0.099 m (1 voxel); every method
# here shares the occupancy map's robot-size inflation (0.5 x 0.5 x 0.3 m robot:
# 3 / 3 / 2 voxels), set in perception, not here.
description: EGO-Planner-style baseline (rebound B-spline optimizer + replanning FSM), static occupancy map only
planner:
  type: ego
  seed: 1                          # random polynomial init (ours: EGO draws from an unseeded generator)
  limits:
    max_vel: 1.5                   # ADAPTED (EGO 2.0 m/s): the limit shared by every method
    max_acc: 2.0                   # ADAPTED (EGO 3.0 m/s^2): the limit shared by every method
  manager:
    control_points_distance: 0.4   # [manager/control_points_distance]
    knot_span_factor: 1.2          # dt = 0.4 / max_vel x 1.2 = 0.32 s here (0.24 s in EGO)
    planning_horizon: 7.5          # [fsm/planning_horizon]
    feasibility_tolerance: 0.05    # [manager/feasibility_tolerance]
    min_target_distance: 0.2       # refuse to plan closer than this to the local target
  fsm:
    thresh_replan_m: 1.5           # [fsm/thresh_replan]: replan every 1.5 m travelled
    thresh_no_replan_m: 2.0        # [fsm/thresh_no_replan]: not within 2 m of the goal
    emergency_time_s: 1.0          # [fsm/emergency_time_]
    safety_check_period_s: 0.05    # 20 Hz safety timer
    safety_check_step_s: 0.01
    stop_speed_mps: 0.1            # leave EMERGENCY_STOP below this speed
    flight_height_m: 1.0           # EGO's clicked goals: z = 1.0 m
    goal_reached_tolerance_m: 0.3  # ours: a trajectory that ends farther from the goal replans
  map:
    virtual_ceil_m: 2.5            # [grid_map/virtual_ceil_height]
    virtual_ground_m: 0.2          # ADAPTED: EGO's ground is the map box edge (-0.01 m); our map
                                   # does not stamp the unseen floor, so the floor plus its
                                   # inflation counts as occupied
  traj_server:
    time_forward_s: 1.0            # [traj_server/time_forward]: yaw toward the point 1 s ahead
    yaw_rate_max_radps: 3.141592653589793  # pi rad/s (the 50/50 yaw low-pass is not reproduced)
    yaw_step_s: 0.01               # 100 Hz command rate
    yaw_min_distance_m: 0.1
    trajectory_sample_step_s: 0.05
  optimization:
    lambda_smooth: 1.0             # [optimization/lambda_smooth]
    lambda_collision: 0.5          # [optimization/lambda_collision]
    lambda_feasibility: 0.1        # [optimization/lambda_feasibility]
    lambda_fitness: 1.0            # [optimization/lambda_fitness]
    dist0: 0.5                     # [optimization/dist0]
    fit_a2: 25.0                   # refine: axial a^2 (hard-coded in EGO)
    fit_b2: 1.0                    # refine: radial b^2
  solver:                          # liblbfgs with More-Thuente line search (EGO: LBFGS-Lite)
    memory: 16
    max_iterations: 200
    rebound_g_epsilon: 0.01
    refine_g_epsilon: 0.001
    max_linesearch: 40
    max_rebounds: 20
    max_restarts: 3
    rebound_min_evaluations: 3
    rebound_max_smoothness_per_point: 0.1
  astar:
    planar: false                  # EGO searches in 3D (26-connected)
    max_nodes: 100000              # ADAPTED: EGO has a 100^3 pool and a 0.2 s wall-clock cap;
    max_iterations: 100000         # ours is bounded by counts (deterministic)
    search_margin_m: 3.0
    min_height_m: 0.3              # the search stays between the virtual ground and ceiling
    max_height_m: 2.5
# EGO-Planner's own grid map (plan_env grid_map, reference notes section 3) instead of the
# authors' ViGO map: its hit/clamp probabilities, ray length, depth filter and update range.
# Kept from the shared map, and why:
# - robot-size inflation (see "Map inflation" above): shared by every method;
# - every depth frame is fused (EGO fuses one frame per 20 Hz timer tick and drops about every
#   third 30 Hz frame: a ROS timing artefact, not a design choice; every method here sees the
#   same 30 Hz stream);
# - EGO's reset of a 5-voxel shell outside the update box to unknown (its forgetting of old
#   obstacles) and the virtual ceiling layer in the map (the ceiling is in `map:` above) are
#   not reproduced; unknown space counts as free for planning in both maps.
perception:
  mode: map_only
  occupancy_map:
    p_hit: 0.65                    # [grid_map/p_hit] (ViGO map: 0.70)
    p_max: 0.90                    # [grid_map/p_max] (ViGO map: 0.97)
    depth_min_m: 0.2               # [grid_map/depth_filter_mindist] (ViGO map: 0.5)
    raycast_max_length_m: 4.5      # [grid_map/max_ray_length] (ViGO map: 5.0)
    depth_filter_margin_px: 1      # [grid_map/depth_filter_margin] (ViGO map: 2)
    local_update_range_m: [5.5, 5.5, 4.5]   # [grid_map/local_update_range_*] (ViGO map: 5, 5, 3)
