// Motion of people-sized moving obstacles: a precomputed, closed-form function of time,
// independent of the drone, so the ground truth of every obstacle at any time is known.
#pragma once

#include <vector>

#include "core/types.h"

namespace vigo {

// A horizontal piecewise-linear path walked at constant speed. Periodic paths (patrol,
// crossing) repeat with their period; aperiodic ones (wander) stop at their last point.
class ObstacleTrajectory {
 public:
  ObstacleTrajectory() = default;
  // `points` are visited in order; `closed_period` true repeats the whole sequence forever.
  // `time_offset_s` shifts where on the path the obstacle is at t = 0.
  ObstacleTrajectory(std::vector<Vec2> points, double speed_mps, bool periodic,
                     double time_offset_s, double height_m);

  Vec3 position(double t) const;  // centre of the obstacle box
  Vec3 velocity(double t) const;  // horizontal velocity
  double period() const { return times_.empty() ? 0.0 : times_.back(); }
  double speed() const { return speed_; }
  const std::vector<Vec2>& points() const { return points_; }

 private:
  int segmentAt(double t, double* local_t) const;
  std::vector<Vec2> points_;
  std::vector<double> times_;  // cumulative arrival time at each point
  double speed_{0.0};
  bool periodic_{false};
  double offset_{0.0};
  double z_{0.9};
};

// Back and forth along `waypoints` (p0 .. pn .. p0 ...).
ObstacleTrajectory makePatrol(const std::vector<Vec2>& waypoints, double speed, double offset,
                              double height);

}  // namespace vigo
