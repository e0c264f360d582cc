// Generates the MuJoCo model (MJCF text) of an environment in memory.
#pragma once

#include <string>
#include <vector>

#include "sim/scenario.h"

namespace vigo {

// Geom groups: what the depth camera renders and what it does not.
constexpr int kWorldGeomGroup = 0;  // floor, static and moving obstacles (rendered)
constexpr int kDroneGeomGroup = 3;  // the drone's own geoms (hidden from its camera)

// Vehicle body parameters shared by the model and the controller.
struct DroneBodySpec {
  double mass_kg{1.0};
  Vec3 inertia{0.0125, 0.0125, 0.02};
  Vec3 hull_size{0.5, 0.5, 0.2};  // collision box, full extents
};

std::string buildMjcf(const EnvironmentSpec& env, const std::vector<MovingObstacle>& movers,
                      const CameraSpec& camera, const EpisodeSpec& episode,
                      const DroneBodySpec& drone, const Vec3& start, double start_yaw);

// The model's name of camera `index` of the rig: "depth" for the forward camera (0), then
// "depth_1", "depth_2", ... for CameraSpec::extra_yaw_deg in order.
inline std::string rigCameraName(int index) {
  return index == 0 ? std::string("depth") : "depth_" + std::to_string(index);
}

}  // namespace vigo
