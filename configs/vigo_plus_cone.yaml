# Ablation of vigo_plus: one key set back (see configs/vigo_plus.yaml), so that this idea's
# contribution is measured against vigo_plus on the same episodes:
#   vigo bench scenarios/crowd.yaml --methods vigo_plus,vigo_plus_cone --db ablation.sqlite
# The vigo_plus before it: the paper's receding-horizon cone, which shrinks to a point at the
# predicted position (no reach ahead for a walker slower than r / T).
base: vigo_plus
description: ViGO+ with the paper's cone instead of the frustum (ablation)
planner:
  dynamic_cost:
    field_shape: cone
