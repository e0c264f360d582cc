#include "runner/visibility.h"

#include <algorithm>
#include <cmath>

namespace vigo {

namespace {
// The pixel of world point `w` shows it, or something no nearer than `slack` in front of it.
bool pointShown(const DepthFrame& frame, const Iso3& cam_T_world, const Vec3& w, double min_z,
                double max_z, double slack) {
  const CameraIntrinsics& k = frame.intrinsics;
  const Vec3 p = cam_T_world * w;
  if (!(p.z() > min_z && p.z() < max_z)) return false;
  const int u = static_cast<int>(std::lround(k.cx + k.fx * p.x() / p.z()));
  const int v = static_cast<int>(std::lround(k.cy + k.fy * p.y() / p.z()));
  if (u < 0 || u >= k.width || v < 0 || v >= k.height) return false;
  const float z = frame.at(u, v);
  return z > 0.0f && z > p.z() - slack;
}
double slackOf(const DynamicObstacle& o) { return 0.5 * o.size.head<2>().norm() + 0.3; }
}  // namespace

std::vector<bool> obstaclesInView(const DepthFrame& frame,
                                  const std::vector<DynamicObstacle>& truth, double range_m) {
  std::vector<bool> out;
  out.reserve(truth.size());
  const Iso3 cam_T_world = frame.world_T_camera.inverse();
  // The pixel sees the obstacle's front face (within its half depth) or nothing closer.
  for (const auto& o : truth)
    out.push_back(pointShown(frame, cam_T_world, o.position, 0.2, range_m, slackOf(o)));
  return out;
}

std::vector<bool> obstaclesVisible(const DepthFrame& frame,
                                   const std::vector<DynamicObstacle>& truth) {
  std::vector<bool> out;
  out.reserve(truth.size());
  const Iso3 cam_T_world = frame.world_T_camera.inverse();
  const Vec3 cam = frame.world_T_camera.translation();
  const double min_z = frame.intrinsics.min_range_m, max_z = frame.intrinsics.max_range_m;
  for (const auto& o : truth) {
    const double slack = slackOf(o);
    bool seen = pointShown(frame, cam_T_world, o.position, min_z, max_z, slack);
    const Vec2 ray = (o.position - cam).head<2>();
    const double r = ray.norm();
    if (!seen && r > 1e-6) {
      const double half = 0.4 * std::min(o.size.x(), o.size.y());
      const Vec3 side = Vec3(-ray.y() / r, ray.x() / r, 0.0) * half;
      seen = pointShown(frame, cam_T_world, o.position + side, min_z, max_z, slack) ||
             pointShown(frame, cam_T_world, o.position - side, min_z, max_z, slack);
    }
    out.push_back(seen);
  }
  return out;
}

}  // namespace vigo
