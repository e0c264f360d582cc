# Ablation of vigo_plus: one key set back (see configs/vigo_plus.yaml), so that this idea's
# contribution is measured against vigo_plus on the same episodes:
#   vigo bench scenarios/crowd.yaml --methods vigo_plus,vigo_plus_escape_unseen_too --db ablation.sqlite
# This is the vigo_plus of the stops before escapes through observed space came first (6aa7649).
base: vigo_plus
description: ViGO+ whose escapes do not prefer observed space (ablation)
planner:
  navigation:
    escape_seen_first: false
