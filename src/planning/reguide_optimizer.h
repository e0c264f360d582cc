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
  // Trajectory position at time t vs the obstacle's linear prediction at t (t within the
  // check horizon). Default: it matches what the receding-horizon field is for.
  kPredicted,
  // Trajectory positions within the check horizon vs the obstacle's current position
  // (what the released code checks; used with the circle-only ablation).
  kCurrent,
};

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
  int lbfgs_max_iterations{100};
  double lbfgs_epsilon{0.01};  // stop when |g| < epsilon max(1, |x|)
  int lbfgs_past{3};           // stop when the cost improved less than delta over `past` steps
  double lbfgs_delta{1e-3};
  int lbfgs_max_linesearch{40};
  double static_safe_distance_m{0.5};  // d_safe of C_static
  bool plan_in_z{false};                // false: z stays fixed (z gradient zeroed)
  bool dynamic_enabled{true};           // false: no C_dynamic and no dynamic check
  RecedingHorizonParams field;
  DynamicCheckMode dynamic_check{DynamicCheckMode::kPredicted};
  double dynamic_check_horizon_s{1.5};
  // Collision in the dynamic check: horizontal centre distance below the obstacle's
  // half-diagonal plus this margin (robot radius and a little slack).
  double dynamic_collision_margin_m{0.45};
  double dynamic_check_step_s{0.05};
  // Static check: spline samples at most this far apart (fraction of the map resolution).
  double static_check_step_fraction{0.5};
  // C_control penalises the norm of every velocity / acceleration control point beyond this
  // fraction of v_max / a_max. By the convex hull property of B-splines the speed and the
  // acceleration of the curve then stay within the limits at the nominal knot interval, so
  // the time scaling below is only a fallback for the residual of the soft penalty (the
  // per-axis penalty let diagonal flight reach sqrt(2) v_max and forced a blanket slow-down).
  double control_limit_ratio{0.95};
  // Sampling step of the speed/acceleration check that sets the uniform time scaling.
  double feasibility_check_step_s{0.05};
  // Re-solves at the scaled knot interval while the scaling exceeds 1 + tolerance.
  int time_refine_iterations{1};
  double time_refine_tolerance{0.05};
  GuidePointConfig guide;
  static ReguideConfig fromConfig(const ConfigNode& optimizer, const ConfigNode& dynamic,
                                  const ConfigNode& guide, double v_max, double a_max);
};

struct ReguideResult {
  bool success{false};
  std::string failure;             // why, when !success
  BsplineTrajectory trajectory;    // time-scaled to the limits (valid on success)
  double time_scale{1.0};          // final knot interval / initial knot interval
  int reguide_iterations{0};       // passes of the Alg. 1 loop
  int solver_iterations{0};        // L-BFGS iterations summed over the passes
  int guide_assignments{0};        // runs that got new guide points
  int last_lbfgs_status{0};
  bool static_collision{false};    // state after the last pass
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
  // obstacle positions are predicted `t - t_from` ahead (kPredicted) or held (kCurrent).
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
