#include "perception/camera_view.h"

#include <cmath>

#include "core/depth_image.h"

namespace vigo {

CameraViewConfig CameraViewConfig::fromConfig(const ConfigNode& node) {
  CameraViewConfig c;
  if (!node.valid()) return c;
  node.expectKeys({"range_m", "fov_rad"});
  c.range_m = node.getPositive("range_m", c.range_m);
  c.fov_rad = node.getInRange("fov_rad", 0.0, 2.0 * M_PI, c.fov_rad);
  return c;
}

bool isInCameraView(const Vec3& point, const Iso3& world_T_camera, const CameraViewConfig& view) {
  const Vec3 p = world_T_camera.inverse() * point;
  // Horizontal test in the optical frame: x right, z forward.
  if (std::hypot(p.x(), p.z()) > view.range_m) return false;
  return std::abs(std::atan2(p.x(), p.z())) <= 0.5 * view.fov_rad;
}

Iso3 cameraPoseFromState(const VehicleState& state) {
  Iso3 t = Iso3::Identity();
  t.linear() = state.attitude.toRotationMatrix() * bodyToOpticalRotation();
  t.translation() = state.position;
  return t;
}

}  // namespace vigo
