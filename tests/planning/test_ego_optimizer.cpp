// The EGO rebound optimizer (ego_optimizer.h) on synthetic maps: a straight line through a
// wall of pillars becomes a collision-free curve; pairs point out of the obstacles; the
// refine phase brings a too-fast curve back to the limits.
#include <gtest/gtest.h>

#include "grid_map.h"
#include "planning/ego_initial_path.h"
#include "planning/ego_optimizer.h"
#include "planning/ego_planner.h"

namespace vigo {
namespace {

using testing::GridMap;

ControlPoints initialLine(const Vec3& from, const Vec3& to, const Vec3& to_vel,
                          const EgoPlannerConfig& cfg, double* dt) {
  BsplineState s;
  s.position = from;
  const auto path = egoPolynomialInit(s, to, to_vel, cfg.knotSpan(), cfg.initialPathParams());
  EXPECT_TRUE(path.has_value());
  *dt = path->dt;
  const auto ctrl = egoFitInitialPath(*path, s);
  EXPECT_TRUE(ctrl.has_value());
  return *ctrl;
}

// Two staggered rows of pillars across the x axis (gaps of about 1.4 m between surfaces).
void addPillarWall(GridMap* map) {
  for (int k = -4; k <= 4; ++k) map->addCylinder(Vec2(2.4, 0.1 + 1.6 * k), 0.25, 0.0, 3.0);
  for (int k = -4; k <= 4; ++k) map->addCylinder(Vec2(3.6, 0.9 + 1.6 * k), 0.25, 0.0, 3.0);
}

TEST(EgoOptimizer, PushesAStraightLineThroughAPillarWallToAFreeCurve) {
  GridMap grid(Vec3(-2, -6, 0), Vec3(16, 12, 3), 0.1, 0.25);
  addPillarWall(&grid);
  const EgoMapView map(grid, 0.2, 2.5);
  const EgoPlannerConfig cfg;
  double dt = 0.0;
  const ControlPoints init = initialLine(Vec3(0, 0, 1), Vec3(7.5, 0, 1), Vec3(1.5, 0, 0), cfg, &dt);
  const EgoOptimizer opt(cfg.optimizer);
  ASSERT_FALSE(opt.collidingSegments(init, map).empty());
  double hit = 0.0;
  ASSERT_TRUE(EgoOptimizer::curveCollides(BsplineTrajectory(init, dt), map, &hit));

  const EgoOptimizeResult r = opt.optimize(init, dt, map);
  ASSERT_TRUE(r.success) << r.failure;
  EXPECT_FALSE(r.pairs.empty());
  // Every pair's direction points from the (initial) colliding point out of the obstacle.
  for (const GuidePair& p : r.pairs) EXPECT_NEAR(p.direction.norm(), 1.0, 1e-9);
  // The part EGO guarantees (first 2/3 of the duration, beyond the wall here) is free,
  // densely sampled.
  const BsplineTrajectory& traj = r.trajectory;
  EXPECT_GT(traj.position(traj.duration() * 2.0 / 3.0).x(), 4.0);
  for (int k = 0; k <= 4000; ++k) {
    const double t = traj.duration() * (2.0 / 3.0) * k / 4000.0;
    ASSERT_FALSE(map.isInflatedOccupied(traj.position(t))) << "t = " << t;
  }
  // The fixed ends hold: starts where asked, ends near the local target.
  EXPECT_LT((traj.position(0) - Vec3(0, 0, 1)).norm(), 1e-9);
  EXPECT_LT((traj.position(traj.duration()) - Vec3(7.5, 0, 1)).norm(), 0.05);
  // Within the limits up to the feasibility tolerance (per axis, control points).
  EXPECT_LE(traj.velocityControlPoints().cwiseAbs().maxCoeff(), cfg.max_vel * 1.15);
  EXPECT_LE(traj.accelerationControlPoints().cwiseAbs().maxCoeff(), cfg.max_acc * 1.3);
}

TEST(EgoOptimizer, PairsPointAwayFromAPillarOnTheLine) {
  GridMap grid(Vec3(-2, -6, 0), Vec3(16, 12, 3), 0.1, 0.25);
  grid.addCylinder(Vec2(3.0, 0.05), 0.3, 0.0, 3.0);
  const EgoMapView map(grid, 0.2, 2.5);
  const EgoPlannerConfig cfg;
  double dt = 0.0;
  const ControlPoints init = initialLine(Vec3(0, 0, 1), Vec3(7.5, 0, 1), Vec3(1.5, 0, 0), cfg, &dt);
  const EgoOptimizer opt(cfg.optimizer);
  const auto segments = opt.collidingSegments(init, map);
  ASSERT_EQ(segments.size(), 1u);
  std::vector<GuidePair> pairs;
  std::string why;
  ASSERT_TRUE(opt.assignPairs(init, segments, map, true, &pairs, &why)) << why;
  ASSERT_FALSE(pairs.empty());
  for (const GuidePair& p : pairs) {
    EXPECT_GT(p.index, segments[0].in);
    EXPECT_LT(p.index, segments[0].out);
    // Anchor just outside the inflated pillar, direction out of it (sideways).
    EXPECT_FALSE(map.isInflatedOccupied(p.point));
    EXPECT_GT(std::abs(p.direction.y()), 0.7);
    // Buried control points have a negative distance to their anchor.
    EXPECT_LT((init.col(p.index) - p.point).dot(p.direction), 0.0);
  }
}

TEST(EgoOptimizer, RefineBringsATooFastCurveBackToTheLimits) {
  GridMap grid(Vec3(-2, -6, 0), Vec3(16, 12, 3), 0.1, 0.25);  // empty
  const EgoMapView map(grid, 0.2, 2.5);
  const EgoPlannerConfig cfg;
  // 7.5 m rest to rest planned for 3 m/s and 6 m/s^2: about 3x too fast.
  EgoPlannerConfig fast = cfg;
  fast.max_vel = 3.0;
  fast.max_acc = 6.0;
  double dt = 0.0;
  const ControlPoints q = initialLine(Vec3(0, 0, 1), Vec3(7.5, 0, 1), Vec3::Zero(), fast, &dt);
  const EgoOptimizer opt(cfg.optimizer);
  EXPECT_GT(opt.exceedRatio(BsplineTrajectory(q, dt)), 1.5);
  const EgoOptimizeResult r = opt.optimize(q, dt, map);
  ASSERT_TRUE(r.success) << r.failure;
  EXPECT_TRUE(r.refined);
  EXPECT_GT(r.trajectory.knotInterval(), dt * 1.5);
  EXPECT_LE(r.trajectory.velocityControlPoints().cwiseAbs().maxCoeff(), cfg.max_vel * 1.2);
}

TEST(EgoOptimizer, FailsWhenTheStartIsInsideAnObstacle) {
  GridMap grid(Vec3(-2, -6, 0), Vec3(16, 12, 3), 0.1, 0.25);
  grid.addCylinder(Vec2(0.1, 0.0), 0.3, 0.0, 3.0);
  const EgoMapView map(grid, 0.2, 2.5);
  const EgoPlannerConfig cfg;
  double dt = 0.0;
  const ControlPoints init = initialLine(Vec3(0, 0, 1), Vec3(7.5, 0, 1), Vec3(1.5, 0, 0), cfg, &dt);
  const EgoOptimizeResult r = EgoOptimizer(cfg.optimizer).optimize(init, dt, map);
  EXPECT_FALSE(r.success);
  EXPECT_FALSE(r.failure.empty());
}

}  // namespace
}  // namespace vigo
