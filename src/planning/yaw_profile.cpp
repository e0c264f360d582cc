#include "planning/yaw_profile.h"

#include <algorithm>
#include <cmath>

namespace vigo {

double wrapAngle(double a) { return std::remainder(a, 2.0 * M_PI); }

YawProfile::YawProfile(double duration, double step, double rate_max, double start_yaw,
                       const Heading& heading)
    : step_(step) {
  const int n = std::clamp(static_cast<int>(std::ceil(duration / step)) + 1, 1, kMaxSamples);
  yaw_.assign(static_cast<std::size_t>(n), start_yaw);
  double yaw = start_yaw;
  const double max_delta = rate_max * step;
  for (int k = 1; k < n; ++k) {
    if (const std::optional<double> target = heading(k * step)) {
      const double diff = wrapAngle(*target - yaw);
      yaw = wrapAngle(yaw + std::clamp(diff, -max_delta, max_delta));
    }
    yaw_[static_cast<std::size_t>(k)] = yaw;
  }
}

double YawProfile::at(double elapsed) const {
  const double s = std::max(0.0, elapsed) / step_;
  const std::size_t i = static_cast<std::size_t>(std::floor(s));
  if (i + 1 >= yaw_.size()) return yaw_.back();
  const double f = s - static_cast<double>(i);
  return wrapAngle(yaw_[i] + f * wrapAngle(yaw_[i + 1] - yaw_[i]));
}

YawProfile::Heading lookAheadHeading(const BsplineTrajectory& traj, double look_ahead_s,
                                     double min_distance_m) {
  return [&traj, look_ahead_s, min_distance_m](double t) -> std::optional<double> {
    const double duration = traj.duration();
    t = std::min(t, duration);
    const Vec3 ahead = traj.position(std::min(t + look_ahead_s, duration)) - traj.position(t);
    if (ahead.head<2>().norm() > min_distance_m) return std::atan2(ahead.y(), ahead.x());
    return std::nullopt;
  };
}

}  // namespace vigo
