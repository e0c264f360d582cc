# Ablation of vigo_plus: one key set back (see configs/vigo_plus.yaml), so that this idea's
# contribution is measured against vigo_plus on the same episodes:
#   vigo bench scenarios/crowd.yaml --methods vigo_plus,vigo_plus_no_keep_in_view --db ablation.sqlite
base: vigo_plus
description: ViGO+ whose heading does not keep a close person seen now in view (ablation)
planner:
  navigation:
    keep_in_view_deg: 0
