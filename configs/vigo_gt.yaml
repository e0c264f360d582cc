# Method "vigo_gt": ViGO with ground-truth moving obstacles (the true obstacles in the camera's
# view) instead of the vision detector and tracker: separates planning from perception errors.
base: vigo
description: ViGO with ground-truth moving obstacles (ablation of perception)
perception:
  mode: ground_truth
