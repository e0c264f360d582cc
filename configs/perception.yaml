# Perception: the vision-aided 3D dynamic map (paper Sec. III-A).
# Defaults are the authors' released values (shared/reference/vigo-code-notes.md sections 1-4);
# entries marked "ours" are not in the released code.
mode: vision            # vision | ground_truth | map_only

occupancy_map:
  resolution_m: 0.1
  p_hit: 0.70
  p_miss: 0.35
  p_min: 0.12
  p_max: 0.97
  p_occ: 0.80
  depth_min_m: 0.5
  depth_max_m: 5.0
  raycast_max_length_m: 5.0
  depth_filter_margin_px: 2
  depth_skip_pixel: 2
  raycast_stop_traversals: 2   # ours; released code: 1 (first traversed voxel); 4: ~99% exact, ~45% slower; 0: exact
  cycle_skip_offset: true      # ours; released: false. The skip grid moves 1 px per frame (no ghosts under a still camera)
  local_update_range_m: [5.0, 5.0, 3.0]   # half extents around the camera (ICRA era)
  robot_size_m: [0.5, 0.5, 0.3]           # inflation: ceil(half size / resolution) voxels

udepth_detector:
  row_downsample: 4          # depth bins = rows / 4 = 120
  column_downsample: 2       # col_scale 0.5
  min_dist_m: 0.01
  max_dist_m: 8.0            # ICRA-era constructor default
  threshold_point: 3         # cell of interest: count >= 3 * row_downsample
  threshold_line: 2          # line kept if sum > 2 * max cell
  min_length_line: 6         # u-map columns
  min_box_area: 25           # u-map cells
  blur_kernel_cols: 5
  blur_kernel_bins: 9
  blur_sigma: 10
  depth_continuity_px: 15    # num_check
  far_depth_factor: 1.3
  ground_height_m: 0.2       # ours: pixels seeing the floor stay out of the u-depth map

map_depth_fusion:
  raw_box_width_limit_upper_m: 1.3
  raw_box_height_limit_upper_m: 2.0
  raw_box_height_clamp_m: 1.9
  inflate_coefficient: 1.15  # map_refinement_inflate_coefficient (code default; yaml key mismatch)
  map_refine_floor_m: 0.2
  square_footprint: max      # ours; released code: mean (see map_depth_fusion.h)
  voxels: observed           # ours; released code: map (occupied or ever cleaned; keeps the trail).
                             #   hit (ours, off): hit now, occupied or not (no leading-edge lag); measured over
                             #   20 runs with hull centres and the trim: position 0.099, false dynamic 27
  hull: faces                # outer voxel faces (as before); centres (ours, off): through the outermost voxel centres
  column_min_fraction: 0.5   # ours; released: none (0.0). Columns with under half the voxels of the fullest one, and
                             #   layers with under half the columns of the fullest one, are depth noise and stay out
                             #   of the hull (a robust top and near face). Measured with the voxel footprint and the tracker
                             #   corrections, 3 runs: position 0.103 -> 0.090, velocity 0.197 -> 0.167, false dynamic 2 -> 5
  footprint: points          # ours; released: voxels (the hull). points: from this frame's depth points inside
                             #   the fused box (no 0.1 m quantisation, no occupancy lag; see map_depth_fusion.h)
  point_skip_px: 2
  point_margin_m: 0.1
  point_trim_fraction: 0.05
  point_min_count: 20
  split_components: true     # ours; released: one box per proposal, too-wide ones dropped (see map_depth_fusion.h)
  component_gap_voxels: 1    # ours; footprint cells with up to this many empty cells between them connect

tracker:
  timestep_s: 0.033          # only when frame times give no positive step
  overlap_threshold: 0.3
  match_distance_m: 0.22
  kf_e_p: 0.3
  kf_e_q: 0.002
  kf_e_r: 0.1                # released: 0.3 (for the voxel footprint's noisier centres)
  avg_velocity_history_size: 10
  velocity_window: 1         # released: one-frame difference (ours: n-frame slope; measured worse)
  turn_window: 6             # ours; released: none (0). Velocity-consistency gate: when the slope of the last
  turn_gate_mps: 1.2         #   6 measured centres differs from the reported velocity by > 1.2 m/s for
  turn_frames: 3             #   3 frames in a row (a turn), the velocity restarts from that slope
  change_frames: 3           # ours; released: none (0). The change detector (dynamic_obstacle_tracker.h): the
  change_gate_mps: 1.0       #   residuals of the last 3 centres against the segment's line grow by more than
  change_offset_ratio: 0.3   #   1.0 m/s along a common direction (offset across it under 0.3 of the growth),
  change_time_min_frames: -0.5  # from zero at a frame between -0.5 and 1.0 after the last fitted centre, with a
  change_time_max_frames: 1.0   # steady footprint: the velocity restarts from their slope through the line's point
  change_base_frames: 12     #   at that time. With the size hold and the distance offset, 20 runs: velocity
  change_min_base_frames: 5  #   0.158 -> 0.094 m/s (steps in results/track_eval.md)
  size_tolerance_m: 0.05     # ours; released: none. The reported velocity holds while the footprint's size differs
  size_window: 15            #   by more than 0.05 m from the median of the previous 15 (a half-hidden person);
                             #   the tolerance is also the change detector's test of a steady footprint
  history_size: 20           # now_history_size
  box_history_size: 50       # pre_history_clean_size
  max_missed_frames: 2       # ours; released code: 0
  ground_thickness_m: 0.0
  latency_compensation_s: 0.0   # ours; released: 0. Reported position predicted ahead by this (0.03 with footprint: voxels)
  surface_offset_m: 0.03        # ours; released: 0. Measured centres move away from the camera by 0.03 m +
  surface_offset_per_m2: 0.0052 #   0.0052 m * d^2 at distance d: the near-side bias of the point footprint, fitted to
                                #   its median radial error at 1-5 m (6 runs; 0.038 m at 1 m, 0.17 m at 5 m). A constant
                                #   0.07 m (before) left a radial velocity bias of ~0.06 m/s at 3-4 m

dynamic_filter:
  velocity_threshold_mps: 0.4
  continuity_thresh: 0.8
  continuity_filter_history_size: 20
  continuity_filter_interval: 10
  vote_history_size: 20
  dynamic_thresh: 16
  static_thresh: 4
  min_votes_dynamic: 20      # ours; released: 1 (confirmed ~6 frames after birth, velocity unconverged);
                             #   measured: 10 or 15 raise recall but triple the false dynamic tracks
  edge_consistency_thresh: 0.5  # ours; released: none (0). Both footprint edges must share the motion
  edge_consistency_frames: 10   # ours; over this many frames (below tracker.history_size) ...
  edge_consistency_min_frames: 3  # ours; ... or fewer while the track is young, but at least this many
  size_ratio_lower: 0.2
  size_ratio_upper: 0.7
  fused_box_width_limit_lower_m: 0.4
  fused_box_width_limit_upper_m: 1.2
  height_limit_lower_m: 1.3
  height_limit_upper_m: 2.0
  lowest_point_limit_m: 0.2
  image_border_px: 8         # ours; released: a field-of-view margin with an inverted test (never active).
                             #   A proposal within 8 px of the image's side votes static: the view cuts it, and its
                             #   visible part moves with the camera (hall, 6 runs: false dynamic 8 -> 0; 2 px the same)

region_cleaning:
  history_size: 50           # pre_history_clean_size
  history_skip: 1
  inflate_coefficient: 1.15
  extra_height_m: 0.2        # clean_extra_dist
  min_step_m: 0.1

ground_truth:                # the simulation fake detector
  view_range_m: 7.0
  view_fov_rad: 1.5708
  clean_margin_m: 0.3
