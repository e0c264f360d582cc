# Ablation of vigo_plus: one key set back (see configs/vigo_plus.yaml), so that this idea's
# contribution is measured against vigo_plus on the same episodes:
#   vigo bench scenarios/crowd.yaml --methods vigo_plus,vigo_plus_waits_when_stuck --db ablation.sqlite
# The vigo_plus before the stuck escape: at rest at the end of its last trajectory with every
# replan failing and no moving obstacle near, it hovers there until the time limit.
base: vigo_plus
description: ViGO+ that hovers where every replan fails and nothing moves near (ablation)
planner:
  navigation:
    stuck_escape_s: 0.0
