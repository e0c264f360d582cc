# Ablation of vigo_plus: one key set back (see configs/vigo_plus.yaml), so that this idea's
# contribution is measured against vigo_plus on the same episodes:
#   vigo bench scenarios/crowd.yaml --methods vigo_plus,vigo_plus_whole_shape --db ablation.sqlite
base: vigo_plus
description: ViGO+ whose shape test ignores where the view cuts a box (ablation)
perception:
  dynamic_filter:
    view_cut_margin_px: 0
