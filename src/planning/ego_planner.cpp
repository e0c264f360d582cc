#include "planning/ego_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "core/rng.h"

namespace vigo {

EgoInitialPathParams EgoPlannerConfig::initialPathParams() const {
  EgoInitialPathParams p;
  p.max_vel = max_vel;
  p.max_acc = max_acc;
  p.ctrl_pt_dist = control_points_distance;
  p.planning_horizon = planning_horizon;
  return p;
}

EgoPlannerConfig EgoPlannerConfig::fromConfig(const ConfigNode& node) {
  node.expectMap();
  node.expectKeys({"type", "seed", "limits", "manager", "fsm", "map", "traj_server", "optimization",
                   "solver", "astar"});
  EgoPlannerConfig c;
  c.seed =
      static_cast<std::uint64_t>(node.getIntInRange("seed", 0, std::numeric_limits<int>::max(), 1));
  if (const ConfigNode n = node.child("limits"); n.valid()) {
    n.expectKeys({"max_vel", "max_acc"});
    c.max_vel = n.getPositive("max_vel", c.max_vel);
    c.max_acc = n.getPositive("max_acc", c.max_acc);
  }
  if (const ConfigNode n = node.child("manager"); n.valid()) {
    n.expectKeys({"control_points_distance", "knot_span_factor", "planning_horizon",
                  "feasibility_tolerance", "min_target_distance"});
    c.control_points_distance = n.getPositive("control_points_distance", c.control_points_distance);
    c.knot_span_factor = n.getPositive("knot_span_factor", c.knot_span_factor);
    c.planning_horizon = n.getPositive("planning_horizon", c.planning_horizon);
    c.feasibility_tolerance = n.getNonNegative("feasibility_tolerance", c.feasibility_tolerance);
    c.min_target_distance = n.getNonNegative("min_target_distance", c.min_target_distance);
  }
  if (const ConfigNode n = node.child("fsm"); n.valid()) {
    n.expectKeys({"thresh_replan_m", "thresh_no_replan_m", "emergency_time_s",
                  "safety_check_period_s", "safety_check_step_s", "stop_speed_mps",
                  "flight_height_m", "goal_reached_tolerance_m"});
    c.thresh_replan_m = n.getPositive("thresh_replan_m", c.thresh_replan_m);
    c.thresh_no_replan_m = n.getNonNegative("thresh_no_replan_m", c.thresh_no_replan_m);
    c.emergency_time_s = n.getNonNegative("emergency_time_s", c.emergency_time_s);
    c.safety_check_period_s =
        n.getInRange("safety_check_period_s", 0.001, 10.0, c.safety_check_period_s);
    c.safety_check_step_s = n.getInRange("safety_check_step_s", 0.001, 1.0, c.safety_check_step_s);
    c.stop_speed_mps = n.getPositive("stop_speed_mps", c.stop_speed_mps);
    c.flight_height_m = n.getDouble("flight_height_m", c.flight_height_m);
    c.goal_reached_tolerance_m =
        n.getPositive("goal_reached_tolerance_m", c.goal_reached_tolerance_m);
  }
  if (const ConfigNode n = node.child("map"); n.valid()) {
    n.expectKeys({"virtual_ground_m", "virtual_ceil_m"});
    c.virtual_ground_m = n.getDouble("virtual_ground_m", c.virtual_ground_m);
    c.virtual_ceil_m = n.getDouble("virtual_ceil_m", c.virtual_ceil_m);
    if (c.virtual_ceil_m <= c.virtual_ground_m)
      n.fail("virtual_ceil_m must be above virtual_ground_m");
  }
  if (const ConfigNode n = node.child("traj_server"); n.valid()) {
    n.expectKeys({"time_forward_s", "yaw_rate_max_radps", "yaw_step_s", "yaw_min_distance_m",
                  "trajectory_sample_step_s"});
    c.time_forward_s = n.getNonNegative("time_forward_s", c.time_forward_s);
    c.yaw_rate_max_radps = n.getPositive("yaw_rate_max_radps", c.yaw_rate_max_radps);
    c.yaw_step_s = n.getInRange("yaw_step_s", 0.001, 1.0, c.yaw_step_s);
    c.yaw_min_distance_m = n.getNonNegative("yaw_min_distance_m", c.yaw_min_distance_m);
    c.trajectory_sample_step_s =
        n.getInRange("trajectory_sample_step_s", 0.001, 1.0, c.trajectory_sample_step_s);
  }
  c.optimizer = EgoOptimizerConfig::fromConfig(node.child("optimization"), node.child("solver"),
                                               node.child("astar"), c.max_vel, c.max_acc,
                                               c.feasibility_tolerance);
  return c;
}

const char* egoFsmStateName(EgoFsmState s) {
  switch (s) {
    case EgoFsmState::kInit:
      return "INIT";
    case EgoFsmState::kWaitTarget:
      return "WAIT_TARGET";
    case EgoFsmState::kGenNewTraj:
      return "GEN_NEW_TRAJ";
    case EgoFsmState::kReplanTraj:
      return "REPLAN_TRAJ";
    case EgoFsmState::kExecTraj:
      return "EXEC_TRAJ";
    case EgoFsmState::kEmergencyStop:
      return "EMERGENCY_STOP";
  }
  return "?";
}

EgoReplanResult EgoPlannerManager::reboundReplan(const BsplineState& start,
                                                 const Vec3& local_target,
                                                 const Vec3& target_velocity, EgoInitMode mode,
                                                 const BsplineTrajectory* previous, double t_prev,
                                                 int consecutive_failures, std::uint64_t seed,
                                                 const StaticMapView& map) const {
  const auto wall_start = std::chrono::steady_clock::now();
  EgoReplanResult r;
  r.local_target = local_target;
  auto done = [&](bool ok, const std::string& why) {
    r.success = ok;
    r.failure = why;
    r.wall_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - wall_start)
            .count();
    return r;
  };
  if ((local_target - start.position).norm() < config_.min_target_distance)
    return done(false, "close to the local target");
  const double dt = config_.knotSpan();
  const EgoInitialPathParams params = config_.initialPathParams();
  std::optional<EgoInitialPath> path;
  switch (mode) {
    case EgoInitMode::kPolynomial:
      path = egoPolynomialInit(start, local_target, target_velocity, dt, params);
      break;
    case EgoInitMode::kRandomPolynomial:
      path = egoRandomPolynomialInit(start, local_target, target_velocity, dt, consecutive_failures,
                                     seed, params);
      break;
    case EgoInitMode::kPreviousTrajectory:
      if (previous != nullptr)
        path =
            egoPreviousTrajectoryInit(*previous, t_prev, local_target, target_velocity, dt, params);
      break;
  }
  if (!path) return done(false, "no initial path");
  const auto ctrl = egoFitInitialPath(*path, start);
  if (!ctrl) return done(false, "B-spline fit of the initial path failed");
  r.optimizer = optimizer_.optimize(*ctrl, path->dt, map);
  if (!r.optimizer.success) return done(false, r.optimizer.failure);
  return done(true, "");
}

EgoPlanner::EgoPlanner(const EgoPlannerConfig& config) : config_(config), manager_(config) {}

void EgoPlanner::reset(const VehicleState& start, const Vec3& goal) {
  stats_ = PlannerStats{};
  last_plan_ = EgoReplanResult{};
  last_failure_.clear();
  state_ = EgoFsmState::kInit;
  have_odom_ = false;
  goal_ = goal;
  goal_.z() = config_.flight_height_m;  // EGO's clicked goals fly at the fixed height
  have_goal_ = true;
  reference_start_ = start.position;
  last_progress_m_ = 0.0;
  gen_attempts_ = 0;
  consecutive_failures_ = 0;
  random_inits_ = 0;
  emergency_stops_ = 0;
  next_safety_check_s_ = -std::numeric_limits<double>::infinity();
  odom_ = start;
  trajectory_.reset();
  trajectory_start_s_ = 0.0;
  yaw_profile_.clear();
  hold_yaw_ = start.yaw();
  stopping_ = false;
  stop_position_ = start.position;
}

void EgoPlanner::changeState(EgoFsmState s) {
  if (s == EgoFsmState::kGenNewTraj && state_ != EgoFsmState::kGenNewTraj) gen_attempts_ = 0;
  state_ = s;
}

double egoLocalTarget(const Vec3& reference_start, const Vec3& goal, double progress,
                      const Vec3& from, const EgoPlannerConfig& config, Vec3* target,
                      Vec3* velocity) {
  const Vec3 span = goal - reference_start;
  const double length = span.norm();
  *target = goal;
  *velocity = Vec3::Zero();
  if (length > 1e-6) {
    // Walk forward along the reference from the last progress point; the first point at
    // least planning_horizon from the start is the target (released getLocalTarget).
    const Vec3 dir = span / length;
    const double step = config.planning_horizon / 20.0;
    double best_s = progress, best_d = std::numeric_limits<double>::infinity();
    const int max_steps = static_cast<int>(std::ceil(length / step)) + 1;
    for (int k = 0; k <= max_steps; ++k) {
      const double s = progress + k * step;
      if (s > length) break;
      const Vec3 p = reference_start + dir * s;
      const double d = (p - from).norm();
      if (d < best_d) {
        best_d = d;
        best_s = s;
      }
      if (d >= config.planning_horizon) {
        *target = p;
        *velocity = dir * config.max_vel;  // cruise speed along the straight reference
        progress = best_s;
        break;
      }
    }
  }
  // Zero target velocity within braking distance of the goal.
  if ((*target - goal).norm() < config.max_vel * config.max_vel / (2.0 * config.max_acc))
    *velocity = Vec3::Zero();
  return progress;
}

void EgoPlanner::localTarget(const Vec3& start, Vec3* target, Vec3* velocity) {
  last_progress_m_ =
      egoLocalTarget(reference_start_, goal_, last_progress_m_, start, config_, target, velocity);
}

bool EgoPlanner::callReboundReplan(const BsplineState& start, EgoInitMode mode, double now,
                                   const StaticMapView& map) {
  Vec3 target, velocity;
  localTarget(start.position, &target, &velocity);
  // Seeded from the config, the episode's count of random inits and the failure count: the
  // same episode draws the same numbers on every machine.
  std::uint64_t seed = 0;
  if (mode == EgoInitMode::kRandomPolynomial) {
    seed = deriveSeed(deriveSeed(config_.seed, static_cast<std::uint64_t>(random_inits_)),
                      static_cast<std::uint64_t>(consecutive_failures_));
    ++random_inits_;
  }
  const BsplineTrajectory* previous = trajectory_ ? &*trajectory_ : nullptr;
  const EgoReplanResult r =
      manager_.reboundReplan(start, target, velocity, mode, previous, now - trajectory_start_s_,
                             consecutive_failures_, seed, map);
  last_plan_ = r;
  stats_.plan_wall_ms.back() += r.wall_ms;
  if (!r.success) {
    ++consecutive_failures_;
    last_failure_ = r.failure;
    return false;
  }
  consecutive_failures_ = 0;
  setTrajectory(r.optimizer.trajectory, now, yawAt(now));
  stopping_ = false;
  return true;
}

bool EgoPlanner::planFromCurrentTraj(double now, const StaticMapView& map) {
  if (!trajectory_) return false;
  stats_.replans += 1;
  stats_.plan_wall_ms.push_back(0.0);
  // Start from the commanded trajectory, not odometry (command continuity, as released).
  const double t = std::clamp(now - trajectory_start_s_, 0.0, trajectory_->duration());
  const BsplineState start = trajectory_->state(t);
  const bool ok = callReboundReplan(start, EgoInitMode::kPreviousTrajectory, now, map) ||
                  callReboundReplan(start, EgoInitMode::kPolynomial, now, map) ||
                  callReboundReplan(start, EgoInitMode::kRandomPolynomial, now, map);
  if (!ok) stats_.failures += 1;
  return ok;
}

void EgoPlanner::tick(const PlannerInput& input) {
  if (input.map == nullptr) {
    last_failure_ = "no map";
    return;
  }
  const EgoMapView map(*input.map, config_.virtual_ground_m, config_.virtual_ceil_m);
  const double now = input.time_s;
  odom_ = input.state;
  have_odom_ = true;
  Vec3 goal = input.goal;
  goal.z() = config_.flight_height_m;
  if ((goal - goal_).norm() > 1e-6) {
    // A new goal: a new straight reference from here.
    goal_ = goal;
    have_goal_ = true;
    reference_start_ = odom_.position;
    last_progress_m_ = 0.0;
    if (state_ == EgoFsmState::kWaitTarget) changeState(EgoFsmState::kGenNewTraj);
    if (state_ == EgoFsmState::kExecTraj) changeState(EgoFsmState::kReplanTraj);
  }

  // The FSM timer (every tick, 100 Hz).
  switch (state_) {
    case EgoFsmState::kInit:
      if (have_odom_) changeState(EgoFsmState::kWaitTarget);
      break;
    case EgoFsmState::kWaitTarget:
      if (have_goal_) {
        have_goal_ = false;  // consumed; set again by a new goal
        changeState(EgoFsmState::kGenNewTraj);
      }
      break;
    case EgoFsmState::kGenNewTraj: {
      // From odometry with zero acceleration; random init from the second attempt on.
      const BsplineState start{odom_.position, odom_.velocity, Vec3::Zero()};
      const EgoInitMode mode =
          gen_attempts_ == 0 ? EgoInitMode::kPolynomial : EgoInitMode::kRandomPolynomial;
      ++gen_attempts_;
      stats_.replans += 1;
      stats_.plan_wall_ms.push_back(0.0);
      if (callReboundReplan(start, mode, now, map)) {
        changeState(EgoFsmState::kExecTraj);
      } else {
        stats_.failures += 1;
        // No trajectory: setpoint() reports none and the loop holds (freeze if it lasts).
        trajectory_.reset();
        stopping_ = false;
      }
      break;
    }
    case EgoFsmState::kReplanTraj:
      if (planFromCurrentTraj(now, map)) changeState(EgoFsmState::kExecTraj);
      break;
    case EgoFsmState::kExecTraj: {
      if (!trajectory_) {
        changeState(EgoFsmState::kGenNewTraj);
        break;
      }
      const double t = now - trajectory_start_s_;
      const double duration = trajectory_->duration();
      const Vec3 pos = trajectory_->position(std::min(t, duration));
      if (t >= duration - 0.01) {
        // The end of the trajectory: the goal, or (if the replans could not keep up) keep
        // trying from where it ended.
        if ((trajectory_->position(duration) - goal_).norm() <= config_.goal_reached_tolerance_m)
          changeState(EgoFsmState::kWaitTarget);
        else
          changeState(EgoFsmState::kReplanTraj);
      } else if ((pos - goal_).norm() < config_.thresh_no_replan_m) {
        // Close to the goal: keep executing.
      } else if ((pos - trajectory_->position(0.0)).norm() < config_.thresh_replan_m) {
        // Less than thresh_replan travelled since this trajectory started.
      } else {
        changeState(EgoFsmState::kReplanTraj);
      }
      break;
    }
    case EgoFsmState::kEmergencyStop:
      if (!stopping_) emergencyStop(odom_, now);
      if (odom_.velocity.norm() < config_.stop_speed_mps) changeState(EgoFsmState::kGenNewTraj);
      break;
  }

  // The safety timer (20 Hz of simulated time).
  if (now + 1e-9 >= next_safety_check_s_) {
    next_safety_check_s_ = now + config_.safety_check_period_s;
    safetyCheck(input, map);
  }
}

void EgoPlanner::safetyCheck(const PlannerInput& input, const StaticMapView& map) {
  if (state_ != EgoFsmState::kExecTraj && state_ != EgoFsmState::kReplanTraj) return;
  if (!trajectory_) return;
  const double now = input.time_s;
  const double duration = trajectory_->duration();
  const double t_now = std::clamp(now - trajectory_start_s_, 0.0, duration);
  // From now to 2/3 of the duration (or to the end once past 2/3).
  const double t_end = t_now < duration * 2.0 / 3.0 ? duration * 2.0 / 3.0 : duration;
  const double step = config_.safety_check_step_s;
  const int n = std::clamp(static_cast<int>(std::floor((t_end - t_now) / step)), 0, 100000);
  for (int k = 0; k <= n; ++k) {
    const double t = t_now + k * step;
    if (!map.isInflatedOccupied(trajectory_->position(t))) continue;
    // Collision ahead: replan at once; if that fails and it is close, stop.
    if (planFromCurrentTraj(now, map)) {
      changeState(EgoFsmState::kExecTraj);
    } else if (t - t_now < config_.emergency_time_s) {
      changeState(EgoFsmState::kEmergencyStop);
      emergencyStop(input.state, now);
    } else {
      changeState(EgoFsmState::kReplanTraj);
    }
    return;
  }
}

void EgoPlanner::emergencyStop(const VehicleState& odom, double now) {
  // The released code's one-shot stop: hold the odometry position with zero velocity and
  // acceleration (the controller brakes). Issued at once, so no other event can skip it.
  hold_yaw_ = yawAt(now);
  stopping_ = true;
  stop_position_ = odom.position;
  trajectory_.reset();
  yaw_profile_.clear();
  ++emergency_stops_;
}

void EgoPlanner::setTrajectory(const BsplineTrajectory& traj, double start_s, double start_yaw) {
  trajectory_ = traj;
  trajectory_start_s_ = start_s;
  // Trajectory server: yaw toward the point time_forward_s ahead, rate-limited; integrated
  // once per trajectory so that setpoint() is a pure function of time.
  yaw_profile_ =
      YawProfile(traj.duration(), config_.yaw_step_s, config_.yaw_rate_max_radps, start_yaw,
                 lookAheadHeading(traj, config_.time_forward_s, config_.yaw_min_distance_m));
  hold_yaw_ = yaw_profile_.last();
}

double EgoPlanner::yawAt(double time_s) const {
  if (stopping_ || !trajectory_ || yaw_profile_.empty()) return hold_yaw_;
  return yaw_profile_.at(time_s - trajectory_start_s_);
}

std::optional<Setpoint> EgoPlanner::setpoint(double time_s) const {
  Setpoint sp;
  if (stopping_) {
    sp.position = stop_position_;
    sp.yaw = hold_yaw_;
    return sp;
  }
  if (!trajectory_) return std::nullopt;
  // After the end the tracked state holds the final position.
  const BsplineState s = trajectory_->trackedState(std::max(0.0, time_s - trajectory_start_s_));
  sp.position = s.position;
  sp.velocity = s.velocity;
  sp.acceleration = s.acceleration;
  sp.yaw = yawAt(time_s);
  return sp;
}

std::vector<Vec3> EgoPlanner::currentTrajectory() const {
  std::vector<Vec3> out;
  if (stopping_) {
    out.push_back(stop_position_);
    return out;
  }
  if (!trajectory_) return out;
  return trajectory_->sampledPositions(config_.trajectory_sample_step_s);
}

std::unique_ptr<Planner> makeEgoPlanner(const ConfigNode& planner_cfg) {
  return std::make_unique<EgoPlanner>(EgoPlannerConfig::fromConfig(planner_cfg));
}

}  // namespace vigo
