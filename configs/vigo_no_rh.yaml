# Method "vigo_no_rh" (paper Table II, "ViGO w/o RH"): ViGO with tracking on, but the dynamic
# cost uses only the circle at each obstacle's current position (no receding-horizon
# prediction cone), and the dynamic collision check looks at current positions only.
base: vigo
description: ViGO without the receding-horizon distance field (current circle only)
planner:
  dynamic_cost:
    use_prediction: false
    check: current
