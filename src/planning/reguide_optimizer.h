// Iterative re-guide optimization (paper Sec. III-E, Alg. 1): minimise
//   a_control C_control + a_smooth C_smooth + a_static C_static + a_dynamic C_dynamic
// over the intermediate control points with L-BFGS (liblbfgs, More-Thuente line search), then
// check the trajectory for static and dynamic collision; re-guide the control points whose
// guide points became invalid, otherwise inflate the offending weight by lambda. Bounded by
// an iteration count only: no wall clock enters a decision.
#pragma once

#include <string>
#include <vector>

#include "core/config.h"
#include "core/map_view.h"
#include "planning/bspline.h"
#include "planning/cost_terms.h"
#include "planning/guide_points.h"

namespace vigo {

// Which obstacle positions the dynamic collision check compares the trajectory with.
enum class DynamicCheckMode {
  // Trajectory positions within the check horizon vs the obstacle's current position
  // (what the released code checks; the paper's Alg. 2 does not say).
  kCurrent,
  // Ours (vigo_plus): trajectory position at time t vs the obstacle's linear prediction at t
  // (t within the check horizon), what the receding-horizon field is for.
  kPredicted,
  // Ours: trajectory position at time t vs every point between the obstacle's current position
  // and its linear prediction at t, so that a person who slows, stops or turns in place (as
  // people do at the ends of their walks) is not flown into where it would have left.
  // Measured and not kept in vigo_plus: crowd.yaml 376 of 420 against 381 (results/vigo_plus.md).
  kSwept,
};

// Form of C_control (paper Eqn. 4).
enum class ControlLimitForm {
  // The norms |V_i|, |A_i| beyond the limits: the paper's "L2 norm ... when the velocity and
  // acceleration exceed the limits". By the convex hull property the curve's speed then stays
  // below v_max in every direction.
  kNorm,
  // Per axis: each component of V_i, A_i beyond +-v_max, +-a_max (the released code): diagonal
  // flight reaches sqrt(2) v_max and the time scaling has to slow the whole trajectory down.
  kAxis,
};

// Defaults are the paper's method (configs/vigo.yaml states each one and says where it
// comes from); the options of ours are off.
struct ReguideConfig {
  double v_max_mps{1.5};
  double a_max_mps2{2.0};
  double weight_control{100.0};
  double weight_smooth{1e-2};
  double weight_static{5.0};
  double weight_dynamic{100.0};
  double inflate_factor{1.5};  // lambda of Alg. 1
  int max_reguide_iterations{8};
  int lbfgs_memory{16};
  int lbfgs_max_iterations{200};
  double lbfgs_epsilon{0.01};  // stop when |g| < epsilon max(1, |x|)
  int lbfgs_past{0};           // > 0: stop when the cost improved less than delta over `past` steps
  double lbfgs_delta{1e-3};
  int lbfgs_max_linesearch{40};
  double static_safe_distance_m{1.0};  // d_safe of C_static
  GuidePenaltyShape static_penalty{GuidePenaltyShape::kCubic};
  bool plan_in_z{false};       // false: z stays fixed (z gradient zeroed)
  bool dynamic_enabled{true};  // false: no C_dynamic and no dynamic check
  RecedingHorizonParams field;
  DynamicCheckMode dynamic_check{DynamicCheckMode::kCurrent};
  // The dynamic check looks this far along the trajectory (large: to its end).
  double dynamic_check_horizon_s{100.0};
  // Collision in the dynamic check: horizontal centre distance below the obstacle radius
  // (field.radius) plus this margin.
  double dynamic_collision_margin_m{0.25};
  double dynamic_check_step_s{0.05};
  // Static check: spline samples at most this far apart (fraction of the map resolution).
  double static_check_step_fraction{0.5};
  ControlLimitForm control_limit{ControlLimitForm::kNorm};
  // C_control penalises velocity / acceleration control points beyond this fraction of
  // v_max / a_max (ours below 1: with the norm form, by the convex hull property the curve
  // then stays within the limits at the nominal knot interval, so the time scaling below is
  // only a fallback for the residual of the soft penalty).
  double control_limit_ratio{1.0};
  // Uniform time scaling after the solve (the released code from late 2023 on): the knot
  // interval grows until the sampled speed and acceleration are within v_max and a_max. false:
  // the limits are the soft C_control alone (the paper's text; the ICRA-era code had no time
  // re-parameterisation).
  bool time_scaling{true};
  // Sampling step of the speed/acceleration check that sets the uniform time scaling.
  double feasibility_check_step_s{0.05};
  // After the uniform time scaling, set the first three control points back to the start
  // state at the scaled knot interval (ours): the trajectory then starts at the current
  // velocity instead of a scaled-down one (with 10 Hz replanning, scaling the start every time
  // decays the speed: 10 m in free space took 18 s instead of 8). false: the whole trajectory
  // is scaled, its start too (the released linearFeasibilityReparam).
  bool anchor_scaled_start{true};
  // Ours: re-solves at the scaled knot interval (start re-anchored) while the scaling exceeds
  // 1 + tolerance, which smooths the junction that re-anchoring makes. 0: the uniform time
  // scaling alone (the released code's linearFeasibilityReparam).
  int time_refine_iterations{0};
  double time_refine_tolerance{0.05};
  GuidePointConfig guide;
  static ReguideConfig fromConfig(const ConfigNode& optimizer, const ConfigNode& dynamic,
                                  const ConfigNode& guide, double v_max, double a_max);
};

struct ReguideResult {
  bool success{false};
  std::string failure;           // why, when !success
  BsplineTrajectory trajectory;  // time-scaled to the limits (valid on success, or last_pass)
  // On a failure after at least one complete pass (re-guide iterations exhausted): the
  // trajectory is the last pass's curve, and static_collision / dynamic_collision say what it
  // meets (for a caller that weighs a contingency).
  bool last_pass{false};
  double time_scale{1.0};     // final knot interval / initial knot interval
  int reguide_iterations{0};  // passes of the Alg. 1 loop
  int solver_iterations{0};   // L-BFGS iterations summed over the passes
  int guide_assignments{0};   // runs that got new guide points
  int last_lbfgs_status{0};
  bool static_collision{false};  // state after the last pass
  bool dynamic_collision{false};
  std::vector<GuidePair> guides;
  std::vector<std::vector<Vec3>> detours;
};

// Collision checks shared by the optimizer and the navigation loop.
struct TrajectoryChecks {
  // Indices of control points that are inflated-occupied or nearest to an occupied spline
  // sample; true if any sample collides. Samples before the first free one are ignored
  // when the start itself is inside the inflation (leaving it is allowed).
  static bool staticCollision(const BsplineTrajectory& traj, const StaticMapView& map,
                              double step_m, double t_from, std::vector<bool>* flagged);
  // True if the trajectory from t_from on meets an obstacle within the check horizon;
  // obstacle positions are predicted `t - t_from` ahead (kPredicted), held (kCurrent), or
  // anywhere between the two (kSwept).
  static bool dynamicCollision(const BsplineTrajectory& traj,
                               const std::vector<DynamicObstacle>& obstacles,
                               const ReguideConfig& config, double t_from);
};

class ReguideOptimizer {
 public:
  explicit ReguideOptimizer(const ReguideConfig& config) : config_(config) {}
  const ReguideConfig& config() const { return config_; }
  // initial: all control points (the first and last 3 stay fixed), knot interval dt.
  ReguideResult optimize(const ControlPoints& initial, double dt, const StaticMapView& map,
                         const std::vector<DynamicObstacle>& obstacles) const;

 private:
  ReguideConfig config_;
};

}  // namespace vigo
