#include "sim/obstacle_motion.h"

#include <algorithm>
#include <cmath>

namespace vigo {

ObstacleTrajectory::ObstacleTrajectory(std::vector<Vec2> points, double speed_mps, bool periodic,
                                       double time_offset_s, double height_m)
    : points_(std::move(points)), speed_(speed_mps), periodic_(periodic), offset_(time_offset_s),
      z_(0.5 * height_m) {
  times_.push_back(0.0);
  for (std::size_t i = 1; i < points_.size(); ++i)
    times_.push_back(times_.back() + (points_[i] - points_[i - 1]).norm() / speed_);
}

int ObstacleTrajectory::segmentAt(double t, double* local_t) const {
  if (points_.size() < 2 || period() <= 0.0) {
    *local_t = 0.0;
    return -1;
  }
  double tt = t + offset_;
  if (periodic_) {
    tt = std::fmod(tt, period());
    if (tt < 0) tt += period();
  } else if (tt >= period()) {
    *local_t = 0.0;
    return -2;  // finished: stands at the last point
  } else if (tt < 0) {
    tt = 0;
  }
  const auto it = std::upper_bound(times_.begin(), times_.end(), tt);
  int i = static_cast<int>(it - times_.begin()) - 1;
  i = std::clamp(i, 0, static_cast<int>(points_.size()) - 2);
  *local_t = tt - times_[i];
  return i;
}

Vec3 ObstacleTrajectory::position(double t) const {
  double lt;
  const int i = segmentAt(t, &lt);
  if (i == -1) return points_.empty() ? Vec3(0, 0, z_) : Vec3(points_[0].x(), points_[0].y(), z_);
  if (i == -2) return Vec3(points_.back().x(), points_.back().y(), z_);
  const Vec2 d = points_[i + 1] - points_[i];
  const double len = d.norm();
  const Vec2 p = len > 0 ? Vec2(points_[i] + d * std::min(1.0, lt * speed_ / len)) : points_[i];
  return Vec3(p.x(), p.y(), z_);
}

Vec3 ObstacleTrajectory::velocity(double t) const {
  double lt;
  const int i = segmentAt(t, &lt);
  if (i < 0) return Vec3::Zero();
  const Vec2 d = points_[i + 1] - points_[i];
  const double len = d.norm();
  if (len <= 0) return Vec3::Zero();
  const Vec2 v = d / len * speed_;
  return Vec3(v.x(), v.y(), 0.0);
}

ObstacleTrajectory makePatrol(const std::vector<Vec2>& waypoints, double speed, double offset,
                              double height) {
  std::vector<Vec2> pts = waypoints;
  for (int i = static_cast<int>(waypoints.size()) - 2; i >= 0; --i) pts.push_back(waypoints[i]);
  return ObstacleTrajectory(pts, speed, true, offset, height);
}

}  // namespace vigo
