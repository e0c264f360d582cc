# Ablation of vigo_plus: one key set back (see configs/vigo_plus.yaml), so that this idea's
# contribution is measured against vigo_plus on the same episodes:
#   vigo bench scenarios/crowd.yaml --methods vigo_plus,vigo_plus_vote_on_mean --db ablation.sqlite
# This is the vigo_plus of 5235c1f: the first-layer vote reads the mean filter speed alone.
base: vigo_plus
description: ViGO+ whose dynamic vote reads the mean filter speed alone (ablation)
perception:
  tracker:
    vote_slope_frames: 0
