# Method "vigo_no_vision" (paper Table II, "ViGO w/o Vision"): ViGO without the vision
# detection. The one change: perception mode map_only, so there is no detector, no tracker,
# no dynamic obstacle (the receding-horizon field is empty) and no dynamic region cleaning;
# moving obstacles reach the planner only as voxels of the occupancy map.
base: vigo
description: ViGO without vision (occupancy map only; no detector, tracker or dynamic cost)
perception:
  mode: map_only
