# Ablation of vigo_plus: one key set back (see configs/vigo_plus.yaml), so that this idea's
# contribution is measured against vigo_plus on the same episodes:
#   vigo bench scenarios/crowd.yaml --methods vigo_plus,vigo_plus_plans_look_aside --db ablation.sqlite
# The vigo_plus before it: along a plan through space the map has never observed the look and
# the keep still turn the heading toward the people (only escapes face their way).
base: vigo_plus
description: ViGO+ whose plans through unseen space keep the camera on the people (ablation)
planner:
  navigation:
    unseen_plan_looks_ahead: false
