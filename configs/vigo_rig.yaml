# Method "vigo_rig" (analysis only): the paper's method (`vigo`) with the rig of three depth
# cameras of `vigo_plus_rig` (forward and +-75 deg, together +-114.6 deg). The paper names
# several cameras as its future work; this row measures what they give its method, with real
# perception. Not a paper row and not the headline: every other ViGO row flies one camera.
base: vigo
description: ViGO (paper) with a rig of three depth cameras (forward and +-75 deg), analysis only

sensor_rig:
  extra_camera_yaw_deg: [75, -75]
