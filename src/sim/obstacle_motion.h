// Motion of people-sized moving obstacles: a precomputed, closed-form function of time,
// independent of the drone, so the ground truth of every obstacle at any time is known.
#pragma once

#include <vector>

#include "core/types.h"

namespace vigo {

// How long a straight leg between two waypoints lasts.
enum class LegTiming {
  Exact,  // length / speed: the leg is walked at the speed
  // max(1, floor(length / speed)) seconds, as the authors' Gazebo obstaclePathPlugin timed its
  // legs (int(distance / velocity)): a leg whose time is not whole is walked a bit faster.
  WholeSeconds,
};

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
  // `leg_timing`: how long each leg lasts (a leg of zero length takes no time either way).
  ObstacleTrajectory(std::vector<Vec2> points, double speed_mps, bool periodic,
                     double time_offset_s, double height_m, double turn_rate_rad_s,
                     LegTiming leg_timing = LegTiming::Exact);

  Vec3 position(double t) const;  // centre of the obstacle box
  Vec3 velocity(double t) const;  // horizontal velocity (zero while turning)
  // Walking time plus the pauses at the waypoints.
  double period() const { return depart_.empty() ? 0.0 : depart_.back(); }
  double speed() const { return speed_; }  // nominal; a whole-second leg may be faster
  // Walking time of the leg from point i to point i + 1 (turns excluded).
  double legDuration(std::size_t i) const { return arrive_[i + 1] - depart_[i]; }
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
  std::vector<double> arrive_;     // arrival time at each point
  std::vector<double> depart_;     // departure time: arrival plus the turn in place
  std::vector<double> leg_speed_;  // walking speed on the leg from each point to the next
  double speed_{0.0};
  double turn_rate_{0.0};
  bool periodic_{false};
  double offset_{0.0};
  double z_{0.9};
};

// Back and forth along `waypoints` (p0 .. pn .. p0 ...), turning in place at both ends and at
// every waypoint in between.
ObstacleTrajectory makePatrol(const std::vector<Vec2>& waypoints, double speed, double offset,
                              double height, double turn_rate_rad_s,
                              LegTiming leg_timing = LegTiming::Exact);
// A closed loop p0 .. pn p0 p1 ... (the authors' <loop>1), turning in place at every waypoint.
ObstacleTrajectory makeLoop(const std::vector<Vec2>& waypoints, double speed, double offset,
                            double height, double turn_rate_rad_s,
                            LegTiming leg_timing = LegTiming::Exact);

}  // namespace vigo
