#include "sim/obstacle_motion.h"

#include <algorithm>
#include <cmath>

namespace vigo {

namespace {
// Segments shorter than this have no direction of their own: the turn waits for the next
// segment that has one (so repeated waypoints neither divide by zero nor turn twice).
constexpr double kMinTurnLength = 1e-9;

// Unsigned angle between two non-zero directions, in [0, pi] (pi for a reversal).
double turnAngle(const Vec2& a, const Vec2& b) {
  return std::atan2(std::abs(a.x() * b.y() - a.y() * b.x()), a.dot(b));
}
}  // namespace

ObstacleTrajectory::ObstacleTrajectory(std::vector<Vec2> points, double speed_mps, bool periodic,
                                       double time_offset_s, double height_m,
                                       double turn_rate_rad_s, LegTiming leg_timing)
    : points_(std::move(points)),
      speed_(speed_mps),
      turn_rate_(turn_rate_rad_s),
      periodic_(periodic),
      offset_(time_offset_s),
      z_(0.5 * height_m) {
  const std::size_t n = points_.size();
  if (n == 0) return;
  // The pause at each point: the turn from the last direction walked to the next one.
  std::vector<double> pause(n, 0.0);
  if (turn_rate_ > 0) {
    Vec2 heading = Vec2::Zero(), first = Vec2::Zero();
    bool moved = false;
    for (std::size_t i = 0; i + 1 < n; ++i) {
      const Vec2 d = points_[i + 1] - points_[i];
      if (d.norm() <= kMinTurnLength) continue;
      if (moved) {
        pause[i] = turnAngle(heading, d) / turn_rate_;
      } else {
        first = d;
      }
      heading = d;
      moved = true;
    }
    // A closed periodic path turns at its end towards its first segment; an open one jumps back
    // to its first point anyway, and an aperiodic one stops at its end.
    if (periodic_ && moved && (points_.back() - points_.front()).norm() <= kMinTurnLength)
      pause[n - 1] = turnAngle(heading, first) / turn_rate_;
  }
  arrive_.push_back(0.0);
  depart_.push_back(pause[0]);
  for (std::size_t i = 1; i < n; ++i) {
    const double length = (points_[i] - points_[i - 1]).norm();
    double walk_s = length / speed_;
    double leg_speed = speed_;
    if (leg_timing == LegTiming::WholeSeconds && length > kMinTurnLength) {
      // The plugin truncates; the tolerance keeps a leg of exactly k seconds at k when its
      // length comes out a rounding error short.
      walk_s = std::max(1.0, std::floor(walk_s + 1e-9));
      leg_speed = length / walk_s;
    }
    arrive_.push_back(depart_.back() + walk_s);
    depart_.push_back(arrive_.back() + pause[i]);
    leg_speed_.push_back(leg_speed);
  }
}

ObstacleTrajectory::Where ObstacleTrajectory::where(double t) const {
  if (points_.size() < 2 || period() <= 0.0) return {};
  const int last = static_cast<int>(points_.size()) - 1;
  double tt = t + offset_;
  if (periodic_) {
    tt = std::fmod(tt, period());
    if (tt < 0) tt += period();
  } else if (tt >= period()) {
    return {last, false, 0.0};  // finished: stands at the last point
  } else if (tt < 0) {
    tt = 0;
  }
  const auto it = std::upper_bound(arrive_.begin(), arrive_.end(), tt);
  const int i = std::clamp(static_cast<int>(it - arrive_.begin()) - 1, 0, last);
  if (i == last || tt < depart_[i]) return {i, false, 0.0};  // turning in place
  return {i, true, tt - depart_[i]};
}

Vec3 ObstacleTrajectory::position(double t) const {
  if (points_.empty()) return Vec3(0, 0, z_);
  const Where w = where(t);
  Vec2 p = points_[w.index];
  if (w.walking) {
    const Vec2 d = points_[w.index + 1] - p;
    const double len = d.norm();
    if (len > 0) p += d * std::min(1.0, w.walked_s * leg_speed_[w.index] / len);
  }
  return Vec3(p.x(), p.y(), z_);
}

Vec3 ObstacleTrajectory::velocity(double t) const {
  const Where w = where(t);
  if (!w.walking) return Vec3::Zero();
  const Vec2 d = points_[w.index + 1] - points_[w.index];
  const double len = d.norm();
  if (len <= 0) return Vec3::Zero();
  const Vec2 v = d / len * leg_speed_[w.index];
  return Vec3(v.x(), v.y(), 0.0);
}

ObstacleTrajectory makePatrol(const std::vector<Vec2>& waypoints, double speed, double offset,
                              double height, double turn_rate_rad_s, LegTiming leg_timing) {
  std::vector<Vec2> pts = waypoints;
  for (int i = static_cast<int>(waypoints.size()) - 2; i >= 0; --i) pts.push_back(waypoints[i]);
  return ObstacleTrajectory(pts, speed, true, offset, height, turn_rate_rad_s, leg_timing);
}

ObstacleTrajectory makeLoop(const std::vector<Vec2>& waypoints, double speed, double offset,
                            double height, double turn_rate_rad_s, LegTiming leg_timing) {
  std::vector<Vec2> pts = waypoints;
  // Closing the loop makes the last point the first, where the trajectory turns towards p1.
  if (!pts.empty() && (pts.back() - pts.front()).norm() > kMinTurnLength)
    pts.push_back(pts.front());
  return ObstacleTrajectory(pts, speed, true, offset, height, turn_rate_rad_s, leg_timing);
}

}  // namespace vigo
