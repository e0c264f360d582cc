// Which obstacles the camera can see: the ground-truth perception mode reports only these,
// and the track evaluator counts recall over them. Same test as the authors' simulation
// fake detector: within +-fov/2 of the viewing direction and within a range.
#pragma once

#include "core/config.h"
#include "core/types.h"

namespace vigo {

struct CameraViewConfig {
  double range_m{7.0};     // color_distance of the current fake detector
  double fov_rad{1.5708};  // horizontal field of view of the fake detector (pi/2)

  static CameraViewConfig fromConfig(const ConfigNode& node);
};

// `world_T_camera` maps the optical frame (z forward, x right, y down) to the world.
bool isInCameraView(const Vec3& point, const Iso3& world_T_camera, const CameraViewConfig& view);

// Optical-frame pose of a forward-looking camera at the vehicle's body origin.
Iso3 cameraPoseFromState(const VehicleState& state);

}  // namespace vigo
