# Ablation of vigo_plus: one key set back (see configs/vigo_plus.yaml), so that this idea's
# contribution is measured against vigo_plus on the same episodes:
#   vigo bench scenarios/crowd.yaml --methods vigo_plus,vigo_plus_no_look --db ablation.sqlite
base: vigo_plus
description: ViGO+ whose heading does not turn toward remembered people (ablation)
planner:
  navigation:
    look_offset_deg: 0
