#include "planning/straight_line_planner.h"

#include <algorithm>
#include <cmath>

namespace vigo {

StraightLineConfig StraightLineConfig::fromConfig(const ConfigNode& node) {
  node.expectKeys({"planner", "cruise_speed", "max_acc", "answers"});
  StraightLineConfig c;
  c.cruise_speed_mps = node.getPositive("cruise_speed", c.cruise_speed_mps);
  c.max_acc_mps2 = node.getPositive("max_acc", c.max_acc_mps2);
  c.answers = node.getBool("answers", c.answers);
  return c;
}

StraightLinePlanner::StraightLinePlanner(const StraightLineConfig& config) : config_(config) {}

void StraightLinePlanner::reset(const VehicleState& start, const Vec3& goal) {
  stats_ = PlannerStats{};
  start_ = start.position;
  goal_ = goal;
  start_time_s_ = start.time_s;
  planned_ = false;
}

void StraightLinePlanner::tick(const PlannerInput& input) {
  if (planned_ || !config_.answers) {
    if (!config_.answers && stats_.replans == 0) {
      stats_.replans = 1;
      stats_.failures = 1;
    }
    return;
  }
  start_time_s_ = input.time_s;
  start_ = input.state.position;
  planned_ = true;
  stats_.replans += 1;
}

std::optional<Setpoint> StraightLinePlanner::setpoint(double time_s) const {
  if (!planned_) return std::nullopt;
  const Vec3 d = goal_ - start_;
  const double len = d.norm();
  Setpoint sp;
  sp.yaw = len > 1e-9 ? std::atan2(d.y(), d.x()) : 0.0;
  if (len < 1e-9) {
    sp.position = goal_;
    return sp;
  }
  const Vec3 dir = d / len;
  // Trapezoidal speed profile along the line.
  const double v = config_.cruise_speed_mps, a = config_.max_acc_mps2;
  double t_acc = v / a, d_acc = 0.5 * a * t_acc * t_acc;
  double vpeak = v;
  if (2 * d_acc > len) {
    t_acc = std::sqrt(len / a);
    d_acc = 0.5 * len;
    vpeak = a * t_acc;
  }
  const double t_cruise = (len - 2 * d_acc) / vpeak;
  const double t = std::max(0.0, time_s - start_time_s_);
  double s, sv, sa;
  if (t < t_acc) {
    s = 0.5 * a * t * t, sv = a * t, sa = a;
  } else if (t < t_acc + t_cruise) {
    s = d_acc + vpeak * (t - t_acc), sv = vpeak, sa = 0;
  } else if (t < 2 * t_acc + t_cruise) {
    const double td = t - t_acc - t_cruise;
    s = d_acc + vpeak * t_cruise + vpeak * td - 0.5 * a * td * td, sv = vpeak - a * td, sa = -a;
  } else {
    s = len, sv = 0, sa = 0;
  }
  sp.position = start_ + dir * s;
  sp.velocity = dir * sv;
  sp.acceleration = dir * sa;
  return sp;
}

std::vector<Vec3> StraightLinePlanner::currentTrajectory() const {
  if (!planned_) return {};
  return {start_, goal_};
}

// `planner_cfg` is a method's `planner:` node; its `type` is the registry's, not a parameter.
std::unique_ptr<Planner> makeStraightLinePlanner(const ConfigNode& planner_cfg) {
  YAML::Node copy = YAML::Clone(planner_cfg.yaml());
  copy.remove("type");
  return std::make_unique<StraightLinePlanner>(
      StraightLineConfig::fromConfig(ConfigNode(copy, planner_cfg.file(), "planner")));
}

}  // namespace vigo
