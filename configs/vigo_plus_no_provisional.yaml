# Ablation of vigo_plus: one key set back (see configs/vigo_plus.yaml), so that this idea's
# contribution is measured against vigo_plus on the same episodes:
#   vigo bench scenarios/crowd.yaml --methods vigo_plus,vigo_plus_no_provisional --db ablation.sqlite
base: vigo_plus
description: ViGO+ without the provisional report to the planner (ablation)
perception:
  dynamic_filter:
    provisional_votes: 0
