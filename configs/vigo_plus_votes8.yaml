# A dropped idea of vigo_plus, kept to reproduce its measurement: confirmation after 8 votes
# (0.27 s) instead of 20. On crowd.yaml it scored as vigo_plus did (366 of 420); with the hit
# voxels it scored 388 against 376 on the suite's runs but 1481 against 1484 on the held-out
# runs 20-99, so it is not in vigo_plus (results/vigo_plus.md):
#   vigo bench scenarios/crowd.yaml --methods vigo_plus,vigo_plus_votes8 --db ablation.sqlite
base: vigo_plus
description: ViGO+ confirming movers after 8 votes (a dropped idea, for its measurement)
perception:
  dynamic_filter:
    min_votes_dynamic: 8
