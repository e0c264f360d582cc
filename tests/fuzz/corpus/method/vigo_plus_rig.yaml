# Method "vigo_plus_rig": `vigo_plus` with two more depth cameras, turned 75 deg to either side
# of the forward one (the paper's stated future work: several cameras). Each is the suite's
# D435i (the same intrinsics, range, noise model and 30 Hz); together they see +-114.6 deg
# (each +-39.6 deg, overlapping by 4.2 deg at each seam). Everything else is `vigo_plus`'s.
# It is its own row, never the headline one: every other method flies the single camera that
# the ViGO+ issue and the paper fix. It measures what a wider view gives with real perception
# (against `vp_fake`-style true people within +-90 deg: results/vigo_plus.md).
base: vigo_plus
description: ViGO+ (ours) with a rig of three depth cameras (forward and +-75 deg), not the single camera

sensor_rig:
  extra_camera_yaw_deg: [75, -75]
