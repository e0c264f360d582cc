// The initial curves of EGO-Planner's reboundReplan (shared/reference/ego-planner-notes.md
// section 2.2), all ignoring obstacles: a quintic from the start state to the local target
// (polynomial init), a two-piece curve through a random mid-point (random polynomial init,
// after repeated failures), and the rest of the current trajectory plus a quintic to the
// new target (previous-trajectory init). Each gives points dt apart with the boundary
// derivatives for the shared least-squares B-spline fit.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "core/types.h"
#include "planning/bspline.h"

namespace vigo {

struct EgoInitialPathParams {
  double max_vel{1.5};
  double max_acc{2.0};
  double ctrl_pt_dist{0.4};  // m between control points
  double planning_horizon{
      7.5};  // m; previous-trajectory init gives up beyond 3x this / ctrl_pt_dist points
  int max_shrink_steps{10};  // bound of the "divide dt by 1.5 and resample" loops
};

// Points dt apart (the curve to fit) and the boundary rows of the fit.
struct EgoInitialPath {
  std::vector<Vec3> points;
  double dt{0.0};
  BsplineBoundary boundary;
};

// The start-to-target duration estimate of the released code (trapezoid profile).
double egoDurationEstimate(double distance, double max_vel, double max_acc);

// Polynomial init: one quintic per axis from (p, v, a) to (target, target_vel, 0).
std::optional<EgoInitialPath> egoPolynomialInit(const BsplineState& start, const Vec3& target,
                                                const Vec3& target_vel, double dt,
                                                const EgoInitialPathParams& params);

// Random polynomial init: through a mid-point offset from the start-target midpoint by up to
// +-0.4 d sideways and +-0.2 d vertically, scaled by 0.989 - 0.978/(n + 0.989) for n
// consecutive failures; the offsets come from a generator seeded with `seed`.
std::optional<EgoInitialPath> egoRandomPolynomialInit(const BsplineState& start, const Vec3& target,
                                                      const Vec3& target_vel, double dt,
                                                      int consecutive_failures, std::uint64_t seed,
                                                      const EgoInitialPathParams& params);

// Previous-trajectory init: the current trajectory from t_now on, then a quintic from its end
// state to the target, re-sampled at equal arc length ctrl_pt_dist. nullopt when that gives
// too many points (the caller then falls back to polynomial init).
std::optional<EgoInitialPath> egoPreviousTrajectoryInit(const BsplineTrajectory& previous,
                                                        double t_now, const Vec3& target,
                                                        const Vec3& target_vel, double dt,
                                                        const EgoInitialPathParams& params);

// The fitted control points, with the first three set exactly from the start state (so that
// the command is continuous where the new trajectory takes over) and the last three from
// the end of the path with the end derivatives (so that it ends at the local target; the
// released code keeps the least-squares values, a few cm off). nullopt if the fit fails or
// gives fewer than 7 points.
std::optional<ControlPoints> egoFitInitialPath(const EgoInitialPath& path,
                                               const BsplineState& start);

}  // namespace vigo
