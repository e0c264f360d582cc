# Perception: the vision-aided 3D dynamic map (paper Sec. III-A), as the authors released it.
# Every method starts from this file; a method overrides only what it changes (its mode, and
# for vigo_plus our additions, each under its own key: configs/vigo_plus.yaml).
# Values are the authors' ICRA-era released values (shared/reference/vigo-code-notes.md
# sections 1-4: map_manager 4423ae5 and the Sept-2022 parameter files). Options of ours are
# listed with their "off" value, which is the released behaviour; what each does when on is
# explained where it is implemented (src/perception/*.h).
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
  raycast_stop_traversals: 1   # released: a ray stops at the first voxel another ray traversed (ours: 2)
  cycle_skip_offset: false     # released: a fixed pixel-skip grid (ours: true)
  update_rate_hz: 20           # released: the latest frame fused on a 20 Hz timer, every third 30 Hz frame dropped (ours: 0, every frame)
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
  drop_ground: false         # released: the floor's pixels enter the u-depth map (ours: true)
  ground_height_m: 0.2       # used only with drop_ground

map_depth_fusion:
  raw_box_width_limit_upper_m: 1.3
  raw_box_height_limit_upper_m: 2.0
  raw_box_height_clamp_m: 1.9
  inflate_coefficient: 1.15  # map_refinement_inflate_coefficient (code default; yaml key mismatch)
  map_refine_floor_m: 0.2
  square_footprint: mean     # released (ours: max)
  voxels: map                # released: occupied or ever cleaned (ours: observed)
  hull: faces                # outer voxel faces (released)
  column_min_fraction: 0.0   # released: no trim (ours: 0.5)
  footprint: voxels          # released: the voxel hull (ours: points)
  point_skip_px: 2           # the `footprint: points` settings (unused here)
  point_margin_m: 0.1
  point_trim_fraction: 0.05
  point_min_count: 20
  split_components: false    # released: one box per proposal, too-wide ones dropped (ours: true)
  component_gap_voxels: 1

tracker:
  timestep_s: 0.033          # only when frame times give no positive step
  overlap_threshold: 0.3
  match_distance_m: 0.22
  kf_e_p: 0.3
  kf_e_q: 0.002
  kf_e_r: 0.3                # released (ours: 0.1)
  avg_velocity_history_size: 10
  velocity_window: 1         # released: one-frame difference
  turn_window: 0             # released: no turn gate (ours: 6)
  turn_gate_mps: 1.2
  turn_frames: 3
  change_frames: 0           # released: no change detector (ours: 3)
  change_gate_mps: 1.0
  change_offset_ratio: 0.3
  change_time_min_frames: -0.5
  change_time_max_frames: 1.0
  change_base_frames: 12
  change_min_base_frames: 5
  size_tolerance_m: 0.05
  size_window: 0             # released: no size hold (ours: 15)
  history_size: 20           # now_history_size
  box_history_size: 50       # pre_history_clean_size
  max_missed_frames: 0       # released: a track dies at its first missed frame (ours: 2)
  ground_thickness_m: 0.0
  latency_compensation_s: 0.0
  surface_offset_m: 0.0      # released: none (ours: 0.03)
  surface_offset_per_m2: 0.0 # released: none (ours: 0.0052)

dynamic_filter:
  velocity_threshold_mps: 0.4
  continuity_thresh: 0.8
  continuity_filter_history_size: 20
  continuity_filter_interval: 10
  vote_history_size: 20
  dynamic_thresh: 16
  static_thresh: 4
  min_votes_dynamic: 1       # released: the latest vote decides while the history is short (ours: 20)
  provisional_votes: 0       # ours, off: no report to the planner before confirmation (ours: 4)
  provisional_ignores_border: false  # ours (vigo_plus: true)
  edge_consistency_thresh: 0.0  # released: no edge-consistency gate (ours: 0.5)
  edge_consistency_frames: 10
  edge_consistency_min_frames: 3
  image_border_px: 0         # released: no image-border rule (ours: 20)
  size_ratio_lower: 0.2
  size_ratio_upper: 0.7
  fused_box_width_limit_lower_m: 0.4
  fused_box_width_limit_upper_m: 1.2
  height_limit_lower_m: 1.3
  height_limit_upper_m: 2.0
  lowest_point_limit_m: 0.2

region_cleaning:
  history_size: 50           # pre_history_clean_size
  history_skip: 1
  inflate_coefficient: 1.15
  extra_height_m: 0.2        # clean_extra_dist
  min_step_m: 0.1

ground_truth:                # mode ground_truth: the true moving obstacles in a cone
  view_range_m: 7.0
  view_fov_rad: 1.5708       # +-45 deg (vigo_gt); the authors' fake detector: pi (vigo_fake)
  clean_margin_m: 0.3
