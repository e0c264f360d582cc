# Ablation of vigo_plus: one key set back (see configs/vigo_plus.yaml), so that this idea's
# contribution is measured against vigo_plus on the same episodes:
#   vigo bench scenarios/crowd.yaml --methods vigo_plus,vigo_plus_votes20 --db ablation.sqlite
base: vigo_plus
description: ViGO+ confirming after 20 votes as before (ablation of the faster confirmation)
perception:
  dynamic_filter:
    min_votes_dynamic: 20
