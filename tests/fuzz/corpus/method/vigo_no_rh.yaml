# Method "vigo_no_rh" (paper Table II, "ViGO w/o RH"): ViGO with tracking on, but without the
# receding-horizon distance field. The one change: the dynamic cost uses only the safe circle
# at each obstacle's current position (no prediction cone). The dynamic collision check is
# vigo's (current positions), so nothing else differs.
base: vigo
description: ViGO without the receding-horizon distance field (current circle only)
planner:
  dynamic_cost:
    use_prediction: false
