# Method "vigo_plus": ViGO with every addition of ours. It starts from the paper's method
# (`base: vigo`) and switches on one idea per key, so that the contribution of any one is a
# one-line override away (for example `vigo sweep` over a key, or a method file with
# `base: vigo_plus` that sets one key back to vigo's value). The same single D435i camera,
# limits, time limit and freeze timeout as every other method; no ground truth.
# It began as the settings that the `vigo` row used before the fidelity change (commit
# b6051e5); the ViGO+ issue's ideas were added since, each measured on crowd.yaml and on
# held-out runs of it. results/vigo_plus.md has what each key measured, the ablation of the
# kept ones, and the ideas that were dropped (their keys stay, off).
base: vigo
description: ViGO+ (ours), ViGO with our planning and perception additions, one key each

planner:
  navigation:
    # Escape on failure (see vigo_planner.h): out of the predicted cones instead of holding in
    # a person's way; only within 100 deg of the heading (the camera sees +-40 deg: a person
    # behind the drone is not in the obstacle list, so a candidate there only looks clear).
    escape_directions: 12
    escape_max_bearing_deg: 100
    # Escapes through space the map has observed are tried before those through unknown space
    # (static collisions after an escape into an unseen tree: crowd runs 0-59 9 -> 2). Kept by
    # a rule written before fresh runs: runs 220-259, 753 of 840 against 748
    # (results/vigo_plus.md).
    escape_seen_first: true
    # Obstacle memory: a person who left the view stays an obstacle for 3 s, coasting at its
    # last velocity (runs 0-3 of the crowd conditions: vigo_gt collisions 10 -> 6 of 84).
    obstacle_memory_s: 3.0
    # Yaw as a sensor (vigo_planner.h): while the memory holds a person not seen now within
    # 4 m, the heading turns from the travel direction toward it by at most 60 deg, so that
    # the camera finds it again (crowd.yaml: 381 of 420 against 373 without, results/vigo_plus.md).
    look_offset_deg: 60
    # Keeping a person in view (vigo_planner.h): while no remembered person draws the look,
    # the heading keeps the nearest moving person seen now within 25 deg of the camera's axis
    # (at most keep_in_view_max_deg, 60 deg, off the way), so that a person the drone passes
    # close by does not slide to the image's side, where the view cuts it into a sliver that
    # fails the shape test and its track dies while it is near. Crowd runs 0-59: 1135 of 1260
    # against 1107 (lost 80 -> 56); fresh runs 180-219: 759 of 840 against 752
    # (results/vigo_plus.md).
    keep_in_view_deg: 25
    # The hull turns a face, not a corner, toward static occupancy it passes within its half
    # diagonal plus 0.05 m (vigo_planner.h): the look and the keep had yawed it 42-44 deg into
    # a pillar it passed outside the inflation (paper.yaml corridor goal 7, runs 2, 3, 5). Kept
    # by a rule written before fresh runs: paper runs 100-139 and crowd runs 300-339, 1539 of
    # 1680 against 1535 (static contacts 10 -> 6; results/vigo_plus.md).
    hull_face_margin_m: 0.05
    stuck_escape_s: 1.0           # at rest with every replan failing for 1 s: escape, nothing moving near or not
    # An escape whose way crosses space the map has never observed faces its way (no look, no
    # keep: vigo_planner.h), so that the camera sees the wall it may fly into; escapes through
    # seen space keep the camera on the people. Found with true people known beside the drone
    # (corridor goal 7: escapes into the unseen right wall). Kept by a rule written before
    # fresh runs: crowd runs 500-539 and paper runs 300-339, 1564 of 1680 against 1558
    # (static contacts 10 -> 6; results/vigo_plus.md).
    unseen_escape_looks_ahead: true
    # Every plan whose first second crosses never-observed space faces its way too (the look
    # and the keep wait), so that a plan swerving beside a walker sees the wall it swerves to.
    # Kept with the frustum below, by a rule written before fresh runs: crowd runs 540-579 and
    # paper runs 340-379, 1557 of 1680 against 1551 (results/vigo_plus.md, results/rules/).
    unseen_plan_looks_ahead: true
    yaw_to_goal: false            # face the travel direction (facing the goal measured worse)
    fallback_path: astar          # re-plan from an A* path when the straight path ends in static collision
  optimizer:
    static_safe_distance_m: 0.5   # the released HEAD distance_threshold (vigo: ICRA-era 1.0)
    static_penalty: cubic_quadratic  # C1 quadratic continuation beyond d_safe (released code)
    control_limit_ratio: 0.95     # within the limits at the nominal knot interval
    time_refine_iterations: 1     # one re-solve at the scaled knot interval (smooths the start's junction)
    lbfgs_max_iterations: 100
    lbfgs_past: 3                 # stop when the cost improves less than 1e-3 over 3 steps
  dynamic_cost:
    obstacle_radius: half_diagonal  # the circle around the whole footprint
    safety_distance_m: 0.8
    vertical_band: true           # the field acts within the person's height +- 0.5 m
    check: predicted              # time-aligned check against the linear predictions
    check_horizon_s: 1.5
    collision_margin_m: 0.45      # robot radius and a little slack
    # The field shrinks from the safe circle to the check's collision circle at the predicted
    # position, not to a point (cost_terms.h): the paper's cone has no reach ahead for a person
    # slower than r / T (0.58 m/s here, so for every person of paper.yaml). Kept with the
    # heading key above (the same rule and windows).
    field_shape: frustum

perception:
  occupancy_map:
    raycast_stop_traversals: 2    # fewer holes in the free space of a static view
    cycle_skip_offset: true       # the pixel-skip grid moves 1 px per frame (no ghosts under a still camera)
    update_rate_hz: 0             # every frame fused (the released map drops every third)
    # Depth from the camera's own 0.2 m (EGO-Planner's grid map), not ViGO's 0.5 m: a person
    # nearer than 0.5 m left no voxel, so its fused box and its track died just before a
    # contact. Kept by a rule written before fresh runs: crowd runs 260-299, 747 of 840 against
    # 744 (runs 0-59: 1127 of 1260 against 1125; results/vigo_plus.md).
    depth_min_m: 0.2
  udepth_detector:
    drop_ground: true             # the floor stays out of the u-depth map
  map_depth_fusion:
    square_footprint: max
    # The voxels the current frame hits, occupied or not yet (map_depth_fusion.h). With
    # `observed` (hit now and occupied) a person walking at the camera vanishes: its face
    # enters a new voxel every 1-2 frames and the map needs 4 hits to turn one occupied.
    # Table I better on every figure (recall 0.53 -> 0.62, false dynamic tracks 12 -> 8);
    # flights: -5 on the suite's runs, +20 over crowd runs 20-139 (results/vigo_plus.md).
    voxels: hit
    column_min_fraction: 0.5      # sparse noise columns and layers stay out of the hull
    footprint: points             # the footprint from this frame's depth points
    split_components: true        # a proposal splits into its connected voxel columns
  tracker:
    kf_e_r: 0.1
    turn_window: 6                # velocity-consistency gate at turns
    change_frames: 3              # the change detector
    size_window: 15               # the size hold of the reported velocity
    max_missed_frames: 2
    # The vote's speed is also the slope of the last 6 measured centres
    # (dynamic_obstacle_tracker.h): a person who starts to walk after standing votes "moving"
    # within a few frames, not 0.35 s later. Kept by a rule written before fresh runs: paper
    # runs 140-179 and crowd runs 340-379, 1546 of 1680 against 1541 (results/vigo_plus.md).
    vote_slope_frames: 6
    surface_offset_m: 0.03        # near-side bias of the point footprint, growing with d^2
    surface_offset_per_m2: 0.0052
  dynamic_filter:
    # No confirmation before 20 votes. Faster confirmation (8 votes, 0.27 s) was tried and
    # dropped twice (configs/vigo_plus_votes8.yaml, results/vigo_plus.md): with the provisional
    # report below it scored the same on crowd.yaml (366 of 420 both ways); with the hit voxels
    # 388 against 376 on the suite's runs, but 1481 against 1484 on held-out runs 20-99.
    min_votes_dynamic: 20
    # The provisional report to the planner (dynamic_obstacle_filter.h): after 4 consistent
    # "moving" votes, before confirmation, without the image-border gate (a person walking in
    # is cut by the image's side); such a track stays in the map, so a mistake costs a detour.
    provisional_votes: 4
    provisional_ignores_border: true
    edge_consistency_thresh: 0.5  # both footprint edges must share the motion
    image_border_px: 8            # a proposal cut by the image's side votes static
    # The shape test of a box the view cuts (dynamic_obstacle_filter.h): a proposal within 8 px
    # (the border gate's margin) of the image's top or bottom has a height that is only a lower
    # bound, since a person near the camera is taller than the view; such a box fails only the
    # bounds its hidden part cannot mend.
    view_cut_margin_px: 8
