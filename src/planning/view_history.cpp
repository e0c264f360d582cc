#include "planning/view_history.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace vigo {

namespace {

constexpr double kDegToRad = M_PI / 180.0;
constexpr double kOffsetStepDeg = 5.0;
constexpr double kThreatSampleS = 0.25;  // the trajectory's positions threats are looked for at

// Calls visit(q) at every kCellM along the horizontal ray from `eye` at angle a, out to
// ViewHistory::kRangeM, until the map is occupied there (at the eye's height).
template <class Visit>
void alongRay(const StaticMapView& map, const Vec3& eye, double a, Visit visit) {
  const Vec2 dir(std::cos(a), std::sin(a));
  for (double s = 0.5 * ViewHistory::kCellM; s <= ViewHistory::kRangeM; s += ViewHistory::kCellM) {
    const Vec2 q = eye.head<2>() + s * dir;
    if (map.isOccupied(Vec3(q.x(), q.y(), eye.z()))) return;
    visit(q);
  }
}

}  // namespace

std::int64_t ViewHistory::key(const Vec2& q) {
  const auto ix = static_cast<std::int64_t>(std::floor(q.x() / kCellM));
  const auto iy = static_cast<std::int64_t>(std::floor(q.y() / kCellM));
  return static_cast<std::int64_t>((static_cast<std::uint64_t>(ix) << 32) ^
                                   static_cast<std::uint32_t>(iy));
}

void ViewHistory::mark(const StaticMapView& map, const Vec3& eye, double yaw, double half_angle,
                       double time_s) {
  const double step = kRayStepDeg * kDegToRad;
  const int n = static_cast<int>(std::floor(2.0 * half_angle / step));
  for (int i = 0; i <= n; ++i)
    alongRay(map, eye, yaw - half_angle + i * step,
             [&](const Vec2& q) { seen_s_[key(q)] = time_s; });
}

double ViewHistory::age(const Vec2& q, double now) const {
  const auto it = seen_s_.find(key(q));
  return it == seen_s_.end() ? std::numeric_limits<double>::infinity() : now - it->second;
}

double threatOffset(const ViewHistory& history, const StaticMapView& map,
                    const BsplineTrajectory& traj, double now, double way,
                    const ThreatLookParams& params) {
  if (params.max_offset_rad <= 0.0 || params.half_angle_rad <= 0.0 || params.horizon_s <= 0.0)
    return 0.0;
  // Where the drone will be, and how far an unseen walker gets by then.
  std::vector<Vec2> at;
  std::vector<double> reach;
  for (double tau = kThreatSampleS; tau <= params.horizon_s + 1e-9; tau += kThreatSampleS) {
    at.push_back(traj.position(std::min(tau, traj.duration())).head<2>());
    reach.push_back(params.walk_speed_mps * tau);
  }
  const auto threat = [&](const Vec2& q) {
    for (std::size_t k = 0; k < at.size(); ++k)
      if ((q - at[k]).squaredNorm() <= reach[k] * reach[k])
        return std::min(1.0, history.age(q, now) / params.horizon_s);
    return 0.0;
  };
  // The weight each ray of the widest view sees, from the trajectory's start.
  const Vec3 eye = traj.position(0.0);
  const double step = ViewHistory::kRayStepDeg * kDegToRad;
  const double span = params.max_offset_rad + params.half_angle_rad;
  const int half_rays = static_cast<int>(std::floor(span / step));
  std::vector<double> ray_weight(2 * half_rays + 1, 0.0);
  for (int i = -half_rays; i <= half_rays; ++i)
    alongRay(map, eye, way + i * step,
             [&](const Vec2& q) { ray_weight[i + half_rays] += threat(q); });
  const auto covered = [&](double offset) {
    double sum = 0.0;
    for (int i = -half_rays; i <= half_rays; ++i)
      if (std::abs(i * step - offset) <= params.half_angle_rad + 1e-9)
        sum += ray_weight[i + half_rays];
    return sum;
  };
  const double ahead = covered(0.0);
  double best = 0.0, best_weight = ahead;
  const int steps =
      static_cast<int>(std::floor(params.max_offset_rad / (kOffsetStepDeg * kDegToRad) + 1e-9));
  for (int j = 1; j <= steps; ++j) {
    for (const double sign : {1.0, -1.0}) {
      const double offset = sign * j * kOffsetStepDeg * kDegToRad;
      const double w = covered(offset);
      if (w > best_weight + 1e-9) {
        best = offset;
        best_weight = w;
      }
    }
  }
  return best_weight > (1.0 + params.min_gain) * ahead + 1e-9 ? best : 0.0;
}

}  // namespace vigo
