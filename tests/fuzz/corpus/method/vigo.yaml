# Method "vigo": ViGO (Xu et al., ICRA 2023) as the paper describes it, with the
# vision-aided dynamic map of configs/perception.yaml (the authors' released perception).
# Where the paper is silent, the authors' released ICRA-era values
# (shared/reference/vigo-code-notes.md; autonomous_flight 23bf91c, trajectory_planner 4f8794e).
# Every option of ours is off here; configs/vigo_plus.yaml switches them on, one key each.
# The ablations start from this file (`base: vigo`) and change exactly what the paper names:
# vigo_no_vision.yaml (no detection: perception.mode map_only) and vigo_no_rh.yaml (no
# receding horizon: dynamic_cost.use_prediction false).
#
# Deviations from the paper and from the released code that stay, and why:
# - Determinism: no wall-clock budget anywhere. The released re-guide loop stops after 30 ms
#   (HEAD) and its A* after 0.2 s; here the loop is bounded by max_reguide_iterations (the
#   released failCount bound of 8) and the A* by node and iteration counts.
# - Limits: v_max 1.5 m/s and a_max 2.0 m/s^2 are shared by every method (the released
#   dynamic navigation used 1.5 / 1.5; the ICRA-era simulation 1.0 / 1.0).
# - Cost forms follow the paper: C_smooth and C_control are in physical units (the paper's
#   V_i = (P_i+1 - P_i)/dt, A_i, J_i with their 1/dt factors, C_control normalised by
#   v_max^2 and a_max^2); the released code drops the dt factors and sums the dynamic cost
#   over 11 prediction discs. The released weights (w_d 5, w_s 1, w_f 1, w_dyn 5) belong to
#   those forms and do not carry over; the weights below were set once when the optimizer
#   was written (commit e9278fe) and have not been tuned to any suite. weight_static = 5 is
#   the released w_d (same form).
# - The receding-horizon field is the paper's cone (the convex hull of the safe circle and
#   the apex O_k, Eqns. 7-8), not the released code's near-constant tube of discs (its integer
#   division n/N, Pitfalls 1); the safe radius is the released one: min(w_x, w_y)/2 + d_dyn.
# - Knot interval 0.2 s with control points ~0.28 m apart (the released HEAD spacing; the
#   ICRA-era code used 0.1 s and 0.1 m at 1.0 m/s); the straight initial path runs at
#   1.4 m/s (released: at the desired speed, which is the limit) and speeds up from the
#   current velocity at 1.8 m/s^2 (released: starts at the desired speed along the heading).
# - Limits: the paper has only the soft C_control. With the weights above the optimizer's
#   smoothing reshapes the straight path's speed profile into a bell that peaks at 2.1 m/s
#   (limit 1.5), so the solved trajectory is scaled uniformly in time to the shared limits as
#   the later released code does (linearFeasibilityReparam; the ICRA-era code had no time
#   re-parameterisation). The released scaling scales the start state too; replanning at
#   10 Hz from the flown trajectory then decays the speed (10 m of free space took 18 s
#   instead of 8), so the first three control points are set back to the start state at the
#   scaled knot interval. The re-solve at that interval (time_refine_iterations) is ours, off.
# - The dynamic collision check of Alg. 2 compares the whole trajectory with the obstacles'
#   current positions, as released, but a collision is within the obstacle radius plus the
#   robot's half width (0.25 m): the released check ignores the robot's size (Pitfalls 6).
# - Planar: z stays at the flight height (released plan_in_z false); the released height-
#   keeping term (whose gradient acts on x, Pitfalls 3) and the 2.0 factor for guide points in
#   unknown space (uncertain_aware_factor, not in the paper) are not reproduced.
# - Failure handling: a failed plan keeps the previous trajectory while it is collision-free,
#   else the drone holds position and replans every period (the released simulation: hover;
#   its RRT + min-snap fallback, used only without moving obstacles, is not reproduced).
description: ViGO as in the paper (vision-aided dynamic map + receding-horizon distance field)
perception:
  mode: vision
planner:
  type: vigo

  # Shared by every method.
  limits:
    v_max: 1.5   # m/s
    a_max: 2.0   # m/s^2

  navigation:
    replan_period_s: 0.1          # 10 Hz (the ICRA-era simulation's B-spline timer), plus at once on collision
    max_path_length_m: 7.0        # released max_path_length: local goal at most this far along the way
    flight_height_m: 1.0          # released takeoff height
    cruise_speed_mps: 1.4         # speed of the straight initial path (near v_max)
    profile_acceleration_mps2: 1.8  # speeds up from the current velocity at ~a_max
    knot_interval_s: 0.2          # B-spline knot interval (control points ~0.28 m apart)
    min_path_samples: 5
    min_plan_distance_m: 0.05     # at the goal and at rest: hover
    max_tracking_error_m: 0.5     # beyond: restart from odometry instead of the trajectory
    yaw_rate_max_radps: 1.5
    yaw_step_s: 0.02
    yaw_min_speed_mps: 0.2
    trajectory_sample_step_s: 0.05
    yaw_to_goal: true             # released: "yaw fixed to the goal direction"
    escape_directions: 0          # ours, off (vigo_plus: 12)
    escape_distance_m: 1.5
    escape_attempts: 3
    escape_max_bearing_deg: 180
    obstacle_memory_s: 0.0        # ours, off (vigo_plus: 3.0)
    obstacle_memory_growth_mps: 0.0  # ours, off (measured no help, see vigo_plus.yaml)
    look_offset_deg: 0.0          # ours, off: look toward a remembered person not seen now
    look_range_m: 4.0
    scan_amplitude_deg: 0.0       # ours, off: sweep the heading about the travel direction
    scan_period_s: 2.0
    fallback_path: none           # ours, off (vigo_plus: astar)
    fallback_clearance_m: 0.3

  optimizer:
    weight_control: 100.0         # alpha_control (see the weights above)
    weight_smooth: 1.0e-2         # alpha_smooth; C_smooth is in physical units (jerk^2, m^2/s^6)
    weight_static: 5.0            # alpha_static (released w_d)
    weight_dynamic: 100.0         # alpha_dynamic
    inflate_factor: 1.5           # lambda of Alg. 1 (paper)
    max_reguide_iterations: 8     # released failCount bound
    static_safe_distance_m: 1.0   # d_safe of C_static (ICRA-era distance_threshold; HEAD 0.5)
    static_penalty: cubic         # paper Eqn. 6: max(d_safe - signDist, 0)^3 (ours: cubic_quadratic)
    control_limit: norm           # paper Eqn. 4: the L2 norm of V_i, A_i beyond the limits (released code: per axis)
    control_limit_ratio: 1.0      # the limits themselves (ours: 0.95)
    time_scaling: true            # uniform time scaling to the limits (the released code's linearFeasibilityReparam)
    anchor_scaled_start: true     # ... keeping the start state (see the deviations above)
    time_refine_iterations: 0     # no re-solve at the scaled interval (ours: 1)
    time_refine_tolerance: 0.05
    feasibility_check_step_s: 0.05
    plan_in_z: false              # released plan_in_z_axis false: planar
    static_check_step_fraction: 0.5
    lbfgs_memory: 16              # released solver settings (EGO-Planner's lbfgs.hpp):
    lbfgs_max_iterations: 200     #   memory 16, 200 iterations, g_epsilon 0.01,
    lbfgs_epsilon: 0.01           #   no delta test (past 0), 40 line-search evaluations
    lbfgs_past: 0
    lbfgs_delta: 1.0e-3
    lbfgs_max_linesearch: 40

  dynamic_cost:
    enabled: true
    use_prediction: true          # the receding-horizon cone (false: "ViGO w/o RH")
    prediction_horizon_s: 2.0     # released prediction_horizon: apex O_k = O_0 + T v
    obstacle_radius: min_half_width  # ICRA-era r = min(w_x, w_y)/2 (ours: half_diagonal)
    safety_distance_m: 1.0        # ICRA-era d_dyn: safe radius = obstacle radius + this
    vertical_band: false          # planar, every height (ours: true, within the height + margin)
    vertical_margin_m: 0.5
    check: current                # released: trajectory vs the obstacles' current positions (ours: predicted)
    check_horizon_s: 100.0        # released: the whole trajectory (ours: 1.5)
    collision_margin_m: 0.25      # collision: within the obstacle radius + the robot half width (ours: 0.45)
    check_step_s: 0.05

  guide_points:
    max_nodes: 20000
    max_iterations: 20000
    search_margin_m: 3.0
    min_height_m: 0.3
    max_height_m: 2.5
