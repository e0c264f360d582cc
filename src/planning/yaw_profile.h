// The heading a planner commands along its trajectory (EGO's trajectory server, ViGO's
// navigation): integrated once per trajectory every `step` seconds, turning toward a target
// heading at most rate_max per second, so that the yaw at a time is a pure function of that
// time (sampled by linear interpolation on the circle).
#pragma once

#include <functional>
#include <optional>
#include <vector>

#include "planning/bspline.h"

namespace vigo {

// The angle in [-pi, pi].
double wrapAngle(double a);

class YawProfile {
 public:
  // At most this many samples: a longer trajectory keeps its last yaw after that (never
  // reached: 2000 s at a 0.01 s step).
  static constexpr int kMaxSamples = 200000;
  // The yaw to turn toward at time t after the start (t = k step, k = 1, 2, ...), or nullopt
  // to keep the current one.
  using Heading = std::function<std::optional<double>(double t)>;

  YawProfile() = default;
  // ceil(duration / step) + 1 samples (at least one), the first start_yaw.
  YawProfile(double duration, double step, double rate_max, double start_yaw,
             const Heading& heading);

  bool empty() const { return yaw_.empty(); }
  void clear() { yaw_.clear(); }
  // The last sample (the yaw the profile ends with); the profile must not be empty.
  double last() const { return yaw_.back(); }
  const std::vector<double>& samples() const { return yaw_; }
  // The yaw `elapsed` seconds after the start: the first sample before it, the last after the
  // end; the profile must not be empty.
  double at(double elapsed) const;

 private:
  double step_{1.0};
  std::vector<double> yaw_;
};

// Toward the point look_ahead_s ahead along traj (both times clamped to its duration), kept
// while that point is at most min_distance_m away horizontally.
YawProfile::Heading lookAheadHeading(const BsplineTrajectory& traj, double look_ahead_s,
                                     double min_distance_m);

}  // namespace vigo
