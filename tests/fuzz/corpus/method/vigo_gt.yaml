# Method "vigo_gt": ViGO+ with the true moving obstacles inside the camera's view (+-45 deg,
# 7 m) instead of the vision detector and tracker: separates our planner's misses from our
# perception's. Not in the suites; for analysis (`vigo bench SUITE --methods vigo_gt`).
base: vigo_plus
description: ViGO+ with ground-truth moving obstacles in the camera's view (ablation of perception)
perception:
  mode: ground_truth
