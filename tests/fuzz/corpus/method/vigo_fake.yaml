# Method "vigo_fake": ViGO with the authors' simulated detector, what the paper's simulated
# ViGO row measured. In simulation the authors' navigation took its moving obstacles from a
# ground-truth "fake detector" (Gazebo model states; shared/reference/vigo-code-notes.md 3.4:
# every obstacle within +-fov/2 = +-90 deg of the heading and within 7 m, no occlusion test,
# the map freed in a 0.3 m margin around each). Otherwise exactly `vigo`: the occupancy map
# from the depth camera, the planner and its settings.
# Differences from the fake detector: the true velocity instead of a 0.1 s finite
# difference of poses, and the obstacle's box centre instead of its base.
base: vigo
description: ViGO with the authors' simulated detector (true moving obstacles within +-90 deg and 7 m)
perception:
  mode: ground_truth
  ground_truth:
    view_fov_rad: 3.141592653589793
    view_range_m: 7.0
