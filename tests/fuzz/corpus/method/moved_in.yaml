base: vigo
description: the moved-in evidence (dropped keys of vigo_plus)
perception:
  map_depth_fusion:
    moved_in_window_s: 1.0
    moved_in_max_range_m: 3.5
    side_cut_width_m: 0.5
    side_cut_moved_in_fraction: 0.5
  dynamic_filter:
    moved_in_min_fraction: 0.5
    moved_in_relief: shape
