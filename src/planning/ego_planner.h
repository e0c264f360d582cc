// The EGO-Planner-style baseline (Zhou et al., RA-L 2021) behind the Planner interface: its
// replanning state machine (INIT, WAIT_TARGET, GEN_NEW_TRAJ, REPLAN_TRAJ, EXEC_TRAJ,
// EMERGENCY_STOP; shared/reference/ego-planner-notes.md section 4) around the rebound
// optimizer of ego_optimizer.h. The FSM runs at every tick (100 Hz), the safety check at
// 20 Hz of simulated time. Moving obstacles reach it only through the occupancy map:
// PlannerInput::obstacles is ignored, as in the original.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/config.h"
#include "planning/bspline.h"
#include "planning/ego_initial_path.h"
#include "planning/ego_optimizer.h"
#include "planning/planner.h"
#include "planning/yaw_profile.h"

namespace vigo {

struct EgoPlannerConfig {
  std::uint64_t seed{1};  // random polynomial init (with the failure count)
  // limits (shared by every method)
  double max_vel{1.5};
  double max_acc{2.0};
  // manager
  double control_points_distance{0.4};
  double knot_span_factor{1.2};  // dt = control_points_distance / max_vel x this
  double planning_horizon{7.5};
  double feasibility_tolerance{0.05};
  double min_target_distance{0.2};  // start closer than this to the local target: refused
  // fsm
  double thresh_replan_m{1.5};
  double thresh_no_replan_m{2.0};
  double emergency_time_s{1.0};
  double safety_check_period_s{0.05};
  double safety_check_step_s{0.01};
  double stop_speed_mps{0.1};
  double flight_height_m{1.0};
  double goal_reached_tolerance_m{0.3};  // trajectory ended this close to the goal: WAIT_TARGET
  // map conventions
  double virtual_ground_m{0.2};
  double virtual_ceil_m{2.5};
  // trajectory server
  double time_forward_s{1.0};
  double yaw_rate_max_radps{3.141592653589793};
  double yaw_step_s{0.01};
  double yaw_min_distance_m{0.1};  // look-ahead closer than this: keep the heading
  double trajectory_sample_step_s{0.05};
  EgoOptimizerConfig optimizer;

  double knotSpan() const { return control_points_distance / max_vel * knot_span_factor; }
  EgoInitialPathParams initialPathParams() const;
  // `node` is the method file's planner: mapping (its `type` key is accepted and ignored).
  static EgoPlannerConfig fromConfig(const ConfigNode& node);
};

enum class EgoFsmState { kInit, kWaitTarget, kGenNewTraj, kReplanTraj, kExecTraj, kEmergencyStop };
const char* egoFsmStateName(EgoFsmState s);

enum class EgoInitMode { kPolynomial, kRandomPolynomial, kPreviousTrajectory };

// One planning call of the manager (reboundReplan): initial curve, fit, optimization.
struct EgoReplanResult {
  bool success{false};
  std::string failure;
  EgoOptimizeResult optimizer;
  Vec3 local_target{Vec3::Zero()};
  double wall_ms{0.0};
};

// The planning manager without the FSM: reusable by tests and the benchmark.
class EgoPlannerManager {
 public:
  explicit EgoPlannerManager(const EgoPlannerConfig& config)
      : config_(config), optimizer_(config.optimizer) {}
  const EgoPlannerConfig& config() const { return config_; }
  // previous/t_prev are used by kPreviousTrajectory only. `map` is used as is (wrap it in an
  // EgoMapView for EGO's virtual ground and ceiling).
  EgoReplanResult reboundReplan(const BsplineState& start, const Vec3& local_target,
                                const Vec3& target_velocity, EgoInitMode mode,
                                const BsplineTrajectory* previous, double t_prev,
                                int consecutive_failures, std::uint64_t seed,
                                const StaticMapView& map) const;

 private:
  EgoPlannerConfig config_;
  EgoOptimizer optimizer_;
};

class EgoPlanner : public Planner {
 public:
  explicit EgoPlanner(const EgoPlannerConfig& config);
  void reset(const VehicleState& start, const Vec3& goal) override;
  void tick(const PlannerInput& input) override;
  // Freezing: while GEN_NEW_TRAJ keeps failing (at the start, or after an emergency stop)
  // there is no trajectory and this returns nullopt, so the loop holds position and the
  // benchmark counts the time as "no valid trajectory" (freeze). During EMERGENCY_STOP it
  // returns the stop setpoint (the odometry position where the stop was called, zero
  // velocity): a valid command that the controller brakes to.
  std::optional<Setpoint> setpoint(double time_s) const override;
  const PlannerStats& stats() const override { return stats_; }
  std::vector<Vec3> currentTrajectory() const override;
  std::string lastFailure() const override { return last_failure_; }

  EgoFsmState state() const { return state_; }
  const EgoPlannerConfig& config() const { return config_; }
  const EgoReplanResult& lastPlan() const { return last_plan_; }
  int emergencyStops() const { return emergency_stops_; }
  const std::optional<BsplineTrajectory>& trajectory() const { return trajectory_; }

 private:
  void changeState(EgoFsmState s);
  // The local target at planning_horizon on the straight reference, and its velocity.
  void localTarget(const Vec3& start, Vec3* target, Vec3* velocity);
  bool callReboundReplan(const BsplineState& start, EgoInitMode mode, double now,
                         const StaticMapView& map);
  bool planFromCurrentTraj(double now, const StaticMapView& map);
  void safetyCheck(const PlannerInput& input, const StaticMapView& map);
  void setTrajectory(const BsplineTrajectory& traj, double start_s, double start_yaw);
  void emergencyStop(const VehicleState& odom, double now);
  double yawAt(double time_s) const;

  EgoPlannerConfig config_;
  EgoPlannerManager manager_;
  PlannerStats stats_;
  EgoReplanResult last_plan_;
  std::string last_failure_;
  EgoFsmState state_{EgoFsmState::kInit};
  bool have_odom_{false};
  bool have_goal_{false};
  Vec3 goal_{Vec3::Zero()};
  Vec3 reference_start_{Vec3::Zero()};
  double last_progress_m_{0.0};
  int gen_attempts_{0};          // consecutive GEN_NEW_TRAJ attempts
  int consecutive_failures_{0};  // consecutive failed planning calls
  int random_inits_{0};          // random inits this episode (seeds the generator)
  int emergency_stops_{0};
  double next_safety_check_s_{0.0};
  VehicleState odom_;
  // The trajectory being executed (nullopt: none) and its start time.
  std::optional<BsplineTrajectory> trajectory_;
  double trajectory_start_s_{0.0};
  YawProfile yaw_profile_;
  double hold_yaw_{0.0};
  // EMERGENCY_STOP: the stop command.
  bool stopping_{false};
  Vec3 stop_position_{Vec3::Zero()};
};

// EGO's local target (released getLocalTarget): walking from `progress` metres along the
// straight reference from `reference_start` to `goal`, the first point at least
// planning_horizon from `from`, with the cruise velocity along the reference (zero within
// braking distance of the goal). Returns the new progress.
double egoLocalTarget(const Vec3& reference_start, const Vec3& goal, double progress,
                      const Vec3& from, const EgoPlannerConfig& config, Vec3* target,
                      Vec3* velocity);

std::unique_ptr<Planner> makeEgoPlanner(const ConfigNode& planner_cfg);

}  // namespace vigo
