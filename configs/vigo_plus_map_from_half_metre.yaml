# Ablation of vigo_plus: one key set back (see configs/vigo_plus.yaml), so that this idea's
# contribution is measured against vigo_plus on the same episodes:
#   vigo bench scenarios/crowd.yaml --methods vigo_plus,vigo_plus_map_from_half_metre --db ablation.sqlite
# This is the vigo_plus of fff43b8: its map takes depth from ViGO's 0.5 m.
base: vigo_plus
description: ViGO+ whose map takes depth from 0.5 m, as ViGO's does (ablation)
perception:
  occupancy_map:
    depth_min_m: 0.5
