// The simplest planner: fly a straight line from the start to the goal at a constant cruise
// speed with trapezoidal acceleration. It ignores obstacles; it exists to exercise the
// lockstep loop and the outcome logic before (and beside) the real planners.
#pragma once

#include <memory>

#include "core/config.h"
#include "planning/planner.h"

namespace vigo {

struct StraightLineConfig {
  double cruise_speed_mps{1.0};
  double max_acc_mps2{1.0};
  // If false the planner never produces a trajectory (used to test freeze detection).
  bool answers{true};
  static StraightLineConfig fromConfig(const ConfigNode& node);
};

class StraightLinePlanner : public Planner {
 public:
  explicit StraightLinePlanner(const StraightLineConfig& config);
  void reset(const VehicleState& start, const Vec3& goal) override;
  void tick(const PlannerInput& input) override;
  std::optional<Setpoint> setpoint(double time_s) const override;
  const PlannerStats& stats() const override { return stats_; }
  std::vector<Vec3> currentTrajectory() const override;

 private:
  StraightLineConfig config_;
  PlannerStats stats_;
  Vec3 start_{Vec3::Zero()};
  Vec3 goal_{Vec3::Zero()};
  double start_time_s_{0.0};
  bool planned_{false};
};

std::unique_ptr<Planner> makeStraightLinePlanner(const ConfigNode& planner_cfg);

}  // namespace vigo
