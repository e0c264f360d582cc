# Ablation of vigo_plus: one key set back (see configs/vigo_plus.yaml), so that this idea's
# contribution is measured against vigo_plus on the same episodes:
#   vigo bench scenarios/crowd.yaml --methods vigo_plus,vigo_plus_observed_voxels --db ablation.sqlite
# This is the vigo_plus of the stops before the hit voxels were kept (commit a9fb58f).
base: vigo_plus
description: ViGO+ whose fusion takes only the hit voxels already occupied (ablation)
perception:
  map_depth_fusion:
    voxels: observed
