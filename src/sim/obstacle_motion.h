// Motion of people-sized moving obstacles: a precomputed, closed-form function of time,
// independent of the drone, so the ground truth of every obstacle at any time is known.
#pragma once

#include <vector>

#include "core/types.h"

namespace vigo {

// A horizontal piecewise-linear path walked at constant speed. Periodic paths (patrol,
// crossing) repeat with their period; aperiodic ones (wander) stop at their last point.
// With a turn rate, the obstacle stops at every waypoint and turns in place towards the next
// segment before walking on (as the authors' Gazebo obstaclePathPlugin did), instead of
// changing its velocity in one step.
class ObstacleTrajectory {
 public:
  ObstacleTrajectory() = default;
  // `points` are visited in order; `periodic` true repeats the whole sequence forever.
  // `time_offset_s` shifts where on the path the obstacle is at t = 0. `turn_rate_rad_s`: the
  // pause at a waypoint is |heading change| / turn rate (0 = turn instantly, no pause). A
  // periodic path whose last point is its first also turns there, where it closes.
  ObstacleTrajectory(std::vector<Vec2> points, double speed_mps, bool periodic,
                     double time_offset_s, double height_m, double turn_rate_rad_s);

  Vec3 position(double t) const;  // centre of the obstacle box
  Vec3 velocity(double t) const;  // horizontal velocity (zero while turning)
  // Walking time plus the pauses at the waypoints.
  double period() const { return depart_.empty() ? 0.0 : depart_.back(); }
  double speed() const { return speed_; }
  double turnRate() const { return turn_rate_; }
  const std::vector<Vec2>& points() const { return points_; }

 private:
  // Where the obstacle is at time t: on the segment from point `index` (walking, for
  // `walked_s` since it left that point) or standing at point `index`.
  struct Where {
    int index{0};
    bool walking{false};
    double walked_s{0.0};
  };
  Where where(double t) const;
  std::vector<Vec2> points_;
  std::vector<double> arrive_;  // arrival time at each point
  std::vector<double> depart_;  // departure time: arrival plus the turn in place
  double speed_{0.0};
  double turn_rate_{0.0};
  bool periodic_{false};
  double offset_{0.0};
  double z_{0.9};
};

// Back and forth along `waypoints` (p0 .. pn .. p0 ...), turning in place at both ends and at
// every waypoint in between.
ObstacleTrajectory makePatrol(const std::vector<Vec2>& waypoints, double speed, double offset,
                              double height, double turn_rate_rad_s);

}  // namespace vigo
