# Method "vigo_no_vision" (paper Table II, "ViGO w/o Vision"): ViGO with the detector and the
# tracker off. Moving obstacles reach the planner only as voxels of the occupancy map: no
# dynamic cost, no dynamic region cleaning.
base: vigo
description: ViGO without vision (no detector, no tracker, no dynamic cost, no map cleaning)
perception:
  mode: map_only
planner:
  dynamic_cost:
    enabled: false
