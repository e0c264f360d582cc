// EGO-Planner's B-spline optimizer (Zhou et al., RA-L 2021; released code as described in
// shared/reference/ego-planner-notes.md section 2): {p, v} pairs from A* around the colliding
// stretches of the control polygon, L-BFGS on jerk + collision + feasibility with the
// "rebound" check inside the solve, a post-check with lambda_c doubling restarts, and the
// refine phase (time re-allocation plus anisotropic fitting) when the limits are exceeded.
// Deterministic: bounded by iteration counts, never by a wall clock.
#pragma once

#include <string>
#include <vector>

#include "core/config.h"
#include "core/map_view.h"
#include "planning/bspline.h"
#include "planning/cost_terms.h"
#include "planning/path_search.h"

namespace vigo {

struct EgoOptimizerConfig {
  double max_vel{1.5};  // m/s, per axis (shared limit of every method)
  double max_acc{2.0};  // m/s^2, per axis
  double lambda_smooth{1.0};
  double lambda_collision{0.5};
  double lambda_feasibility{0.1};
  double lambda_fitness{1.0};
  double dist0{0.5};    // clearance s_f of the collision hinge (m)
  double fit_a2{25.0};  // anisotropic fitting: axial a^2
  double fit_b2{1.0};   // radial b^2
  double feasibility_tolerance{0.05};
  // L-BFGS (liblbfgs, More-Thuente line search).
  int lbfgs_memory{16};
  int lbfgs_max_iterations{200};
  double rebound_g_epsilon{0.01};
  double refine_g_epsilon{0.001};
  int lbfgs_max_linesearch{40};
  // Rebound loop.
  int max_rebounds{20};            // L-BFGS runs per optimization
  int max_restarts{3};             // post-check restarts with lambda_c doubling
  int rebound_min_evaluations{3};  // the in-solve check runs after this many evaluations...
  double rebound_max_smoothness_per_point{0.1};  // ...and once J_s / free points is below this
  AstarConfig astar;
  static EgoOptimizerConfig fromConfig(const ConfigNode& optimization, const ConfigNode& solver,
                                       const ConfigNode& astar, double max_vel, double max_acc,
                                       double feasibility_tolerance);
};

// A colliding stretch of the control polygon: control points in..out (both outside).
struct EgoSegment {
  int in{-1};
  int out{-1};
};

struct EgoOptimizeResult {
  bool success{false};
  std::string failure;
  BsplineTrajectory trajectory;
  int lbfgs_runs{0};   // rebound phase runs (each rebound restarts L-BFGS)
  int rebounds{0};     // in-solve rebound events
  int restarts{0};     // post-check restarts (lambda_c doubled)
  int evaluations{0};  // cost evaluations, both phases
  bool refined{false};
  double exceed_ratio{1.0};      // time stretch of the refine phase (1 = not refined)
  std::vector<GuidePair> pairs;  // {p, v} pairs of the final rebound run
};

class EgoOptimizer {
 public:
  explicit EgoOptimizer(const EgoOptimizerConfig& config) : config_(config) {}
  const EgoOptimizerConfig& config() const { return config_; }

  // Full pipeline on an initial control polygon (first and last 3 points fixed), knot
  // interval dt: pairs, rebound optimization, post-check, refine.
  EgoOptimizeResult optimize(const ControlPoints& initial, double dt,
                             const StaticMapView& map) const;

  // The steps, public for tests.
  // Colliding segments of the control polygon, from point 3 to about 2/3 of the polygon.
  std::vector<EgoSegment> collidingSegments(const ControlPoints& q, const StaticMapView& map) const;
  // {p, v} pairs of the free points strictly inside each segment from an A* path between its
  // ends. Returns false (and no pairs) if any A* fails, as the released code does.
  bool assignPairs(const ControlPoints& q, const std::vector<EgoSegment>& segments,
                   const StaticMapView& map, bool propagate, std::vector<GuidePair>* pairs,
                   std::string* why) const;
  // Curve check from t = 0 to 2/3 of the duration at about one voxel per step; on a hit
  // returns true and its time.
  static bool curveCollides(const BsplineTrajectory& traj, const StaticMapView& map,
                            double* hit_time);
  // The largest per-axis velocity / acceleration control point ratio beyond the tolerance,
  // or 1 if within it.
  double exceedRatio(const BsplineTrajectory& traj) const;

 private:
  friend struct EgoObjective;
  EgoOptimizeResult fail(EgoOptimizeResult r, const std::string& why) const;
  // Refine phase; returns the refined control points and knot interval, or false.
  bool refine(const BsplineTrajectory& traj, double ratio, const StaticMapView& map,
              BsplineTrajectory* out, int* evaluations, std::string* why) const;

  EgoOptimizerConfig config_;
};

// EGO's map conventions on top of our map view: a virtual ceiling (EGO: one inflated layer
// at virtual_ceil_height) and a virtual ground below which everything counts as occupied.
class EgoMapView : public StaticMapView {
 public:
  EgoMapView(const StaticMapView& base, double ground_m, double ceiling_m)
      : base_(base), ground_(ground_m), ceiling_(ceiling_m) {}
  double resolution() const override { return base_.resolution(); }
  bool isInflatedOccupied(const Vec3& p) const override {
    return p.z() < ground_ || p.z() > ceiling_ || base_.isInflatedOccupied(p);
  }
  bool isOccupied(const Vec3& p) const override { return base_.isOccupied(p); }
  bool isUnknown(const Vec3& p) const override { return base_.isUnknown(p); }

 private:
  const StaticMapView& base_;
  double ground_;
  double ceiling_;
};

}  // namespace vigo
