# Ablation of vigo_plus: one key set back (see configs/vigo_plus.yaml), so that this idea's
# contribution is measured against vigo_plus on the same episodes:
#   vigo bench scenarios/crowd.yaml --methods vigo_plus,vigo_plus_map_at_20hz --db ablation.sqlite
# The released map fuses the latest depth frame on a 20 Hz timer; vigo_plus fuses every frame.
base: vigo_plus
description: ViGO+ whose map fuses depth frames at the released 20 Hz (ablation)
perception:
  occupancy_map:
    update_rate_hz: 20
