# Ablation of vigo_plus: one key set back (see configs/vigo_plus.yaml), so that this idea's
# contribution is measured against vigo_plus on the same episodes:
#   vigo bench scenarios/crowd.yaml --methods vigo_plus,vigo_plus_corner_hull --db ablation.sqlite
# This is the vigo_plus of 50b637f: the look and the keep may turn a corner of the hull toward
# a wall or a pillar it passes close by.
base: vigo_plus
description: ViGO+ whose heading ignores the hull's corners near static occupancy (ablation)
planner:
  navigation:
    hull_face_margin_m: 0.0
