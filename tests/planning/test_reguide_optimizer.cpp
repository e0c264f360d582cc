// The iterative re-guide optimizer (Alg. 1) on synthetic problems: a wall of pillars, a
// person walking across the path (receding horizon vs circle only), and a blocked problem.
#include <gtest/gtest.h>

#include <cstdio>

#include "grid_map.h"
#include "planning/reguide_optimizer.h"
#include "planning/vigo_planner.h"
#include "shipped_methods.h"

namespace vigo {
namespace {

using testing::GridMap;

struct Pillar {
  Vec2 c;
  double r;
};

// The paper's method (the struct defaults are configs/vigo.yaml's values) and ours.
VigoPlannerConfig defaultConfig() { return VigoPlannerConfig{}; }
VigoPlannerConfig plusConfig() {
  return VigoPlannerConfig::fromConfig(testing::shippedPlannerYaml("vigo_plus"));
}

ControlPoints initial(const Vec3& from, const Vec3& to, const VigoPlannerConfig& cfg) {
  BsplineState s;
  s.position = from;
  const auto c = initialControlPoints(s, to, cfg);
  EXPECT_TRUE(c.has_value());
  return *c;
}

double minClearance(const BsplineTrajectory& traj, const std::vector<Pillar>& pillars) {
  double best = 1e9;
  for (int k = 0; k <= 2000; ++k) {
    const Vec3 p = traj.position(traj.duration() * k / 2000);
    for (const Pillar& q : pillars) best = std::min(best, (p.head<2>() - q.c).norm() - q.r);
  }
  return best;
}

TEST(ReguideOptimizer, ThroughAWallOfPillarsCollisionFreeWithClearance) {
  const double inflation = 0.3;
  GridMap map(Vec3(-2, -6, 0), Vec3(16, 12, 3), 0.1, inflation);
  std::vector<Pillar> pillars;
  // A staggered double row across the straight line, gaps of 1.5 m between surfaces.
  for (int k = -4; k <= 4; ++k) pillars.push_back({Vec2(4.0, 0.1 + 1.8 * k), 0.3});
  for (int k = -4; k <= 4; ++k) pillars.push_back({Vec2(5.5, 1.0 + 1.8 * k), 0.3});
  for (const Pillar& p : pillars) map.addCylinder(p.c, p.r, 0.0, 3.0);

  const VigoPlannerConfig cfg = defaultConfig();
  const ControlPoints init = initial(Vec3(0, 0, 1), Vec3(7, 0, 1), cfg);
  const BsplineTrajectory straight(init, cfg.knot_interval_s);
  ASSERT_TRUE(TrajectoryChecks::staticCollision(straight, map, 0.05, 0.0, nullptr));

  const ReguideOptimizer opt(cfg.optimizer);
  const ReguideResult r = opt.optimize(init, cfg.knot_interval_s, map, {});
  ASSERT_TRUE(r.success) << r.failure;
  EXPECT_FALSE(r.guides.empty());
  for (int k = 0; k <= 3000; ++k)
    ASSERT_FALSE(map.isInflatedOccupied(r.trajectory.position(r.trajectory.duration() * k / 3000)));
  // Free of the inflated map means the robot keeps at least the inflation from the surfaces.
  EXPECT_GT(minClearance(r.trajectory, pillars), inflation - 0.1);
  EXPECT_LE(r.trajectory.maxSpeed(0.01), cfg.v_max_mps * 1.01);
  EXPECT_LE(r.trajectory.maxAccelerationNorm(0.01), cfg.a_max_mps2 * 1.01);
  // Ends where it was asked to, at rest.
  EXPECT_LT((r.trajectory.position(r.trajectory.duration()) - Vec3(7, 0, 1)).norm(), 1e-9);
  EXPECT_LT((r.trajectory.position(0) - Vec3(0, 0, 1)).norm(), 1e-9);
}

double maxConePenetration(const BsplineTrajectory& traj, const RecedingHorizonField& field) {
  double worst = -1e9;
  for (int k = 0; k <= 1000; ++k)
    worst =
        std::max(worst, field.penetration(0, traj.position(traj.duration() * k / 1000), nullptr));
  return worst;
}

struct ConeResult {
  double pen_rh{0.0}, pen_circle{0.0}, pen_rh_now{0.0}, pen_circle_now{0.0}, y_at_4{0.0};
};

// One solve with the receding-horizon field and one with the current circle only (the
// "w/o RH" ablation: use_prediction false; its check compares with the current position, as
// vigo's does already), both judged against the predicted cone.
// The initial path: straight, at 1.2 m/s, speeding up at 1 m/s^2.
ConeResult personWalkingAcross(VigoPlannerConfig rh) {
  rh.cruise_speed_mps = 1.2;
  rh.profile_acceleration_mps2 = 1.0;
  GridMap map(Vec3(-2, -6, 0), Vec3(16, 12, 3), 0.1, 0.3);  // empty
  DynamicObstacle person;
  person.id = 3;
  person.position = Vec3(4.0, -1.5, 0.9);
  person.velocity = Vec3(0.0, 1.0, 0.0);
  person.size = Vec3(0.5, 0.5, 1.8);

  VigoPlannerConfig circle = rh;
  circle.optimizer.field.use_prediction = false;
  circle.optimizer.dynamic_check = DynamicCheckMode::kCurrent;
  const ControlPoints init = initial(Vec3(0, 0, 1), Vec3(8, 0, 1), rh);

  const ReguideResult with_rh =
      ReguideOptimizer(rh.optimizer).optimize(init, rh.knot_interval_s, map, {person});
  const ReguideResult only_circle =
      ReguideOptimizer(circle.optimizer).optimize(init, circle.knot_interval_s, map, {person});
  EXPECT_TRUE(with_rh.success) << with_rh.failure;
  EXPECT_TRUE(only_circle.success) << only_circle.failure;

  // Judge both against the receding-horizon region (the predicted cone).
  const RecedingHorizonField cone({person}, rh.optimizer.field);
  const RecedingHorizonField now({person}, circle.optimizer.field);
  ConeResult r;
  r.pen_rh = maxConePenetration(with_rh.trajectory, cone);
  r.pen_circle = maxConePenetration(only_circle.trajectory, cone);
  r.pen_rh_now = maxConePenetration(with_rh.trajectory, now);
  r.pen_circle_now = maxConePenetration(only_circle.trajectory, now);
  // Where the trajectory crosses the person's line.
  for (int k = 0; k <= 1000; ++k) {
    const Vec3 p = with_rh.trajectory.position(with_rh.trajectory.duration() * k / 1000);
    if (std::abs(p.x() - 4.0) < 0.02) r.y_at_4 = p.y();
  }
  std::printf("cone depth: RH %.3f, circle only %.3f; RH crosses the person's line at y = %.2f\n",
              r.pen_rh, r.pen_circle, r.y_at_4);
  return r;
}

TEST(ReguideOptimizer, PersonWalkingAcrossBendsAwayFromThePredictedCone) {
  // The paper's method (its check looks at the current position only, so the cone cost does
  // the work) and ours with the paper's cone (the time-aligned check also raises the dynamic
  // weight).
  VigoPlannerConfig plus_cone = plusConfig();
  plus_cone.optimizer.field.shape = FieldShape::kCone;
  for (const VigoPlannerConfig& cfg : {defaultConfig(), plus_cone}) {
    const ConeResult r = personWalkingAcross(cfg);
    EXPECT_GT(r.pen_circle, 0.2) << "the circle-only trajectory should cut through the cone";
    // The cubic penalty is soft: a small residual depth remains, far below the circle-only one.
    EXPECT_LT(r.pen_rh, 0.15) << "the RH trajectory should keep out of the cone";
    EXPECT_LT(r.pen_rh, 0.6 * r.pen_circle);
    EXPECT_LT(r.pen_rh_now, 0.1);  // both keep out of the current circle
    EXPECT_LT(r.pen_circle_now, 0.1);
    EXPECT_GT(std::abs(r.y_at_4), 0.25);  // bends away where it crosses the person's line
  }
  // vigo_plus's frustum (ours) is a larger region, ending in the collision circle 2 m on: the
  // soft cost leaves a deeper residual in it (0.38 m), still under half the circle-only
  // trajectory's (0.89 m), and the plan bends farther away (y = 0.92 m where it crosses).
  const ConeResult f = personWalkingAcross(plusConfig());
  EXPECT_LT(f.pen_rh, 0.6 * f.pen_circle);
  EXPECT_LT(f.pen_rh_now, 0.1);
  EXPECT_GT(std::abs(f.y_at_4), 0.6);
}

// C_control keeps the limits at the nominal knot interval: a diagonal path at the cruise
// speed (per-axis components below v_max, norm not) and a start moving across the path need
// no blanket slow-down, and the result is within the limits.
TEST(ReguideOptimizer, ControlCostKeepsTheLimitsWithoutSlowingDown) {
  const VigoPlannerConfig cfg = plusConfig();
  GridMap map(Vec3(-10, -10, 0), Vec3(20, 20, 3), 0.1, 0.3);
  const ReguideOptimizer opt(cfg.optimizer);
  BsplineState s;
  s.position = Vec3(0, 0, 1);
  for (const Vec3& v0 : {Vec3(1.0, 1.0, 0.0), Vec3(0.0, 1.4, 0.0)}) {
    s.velocity = v0;
    const auto init = initialControlPoints(s, Vec3(5, 5, 1), cfg);
    ASSERT_TRUE(init.has_value());
    const ReguideResult r = opt.optimize(*init, cfg.knot_interval_s, map, {});
    ASSERT_TRUE(r.success) << r.failure;
    std::printf("v0 %.1f %.1f: time scale %.3f, peak speed %.3f, peak acc %.3f\n", v0.x(), v0.y(),
                r.time_scale, r.trajectory.maxSpeed(0.01), r.trajectory.maxAccelerationNorm(0.01));
    EXPECT_LT(r.time_scale, 1.1);
    EXPECT_LE(r.trajectory.maxSpeed(0.01), cfg.v_max_mps * 1.01);
    EXPECT_LE(r.trajectory.maxAccelerationNorm(0.01), cfg.a_max_mps2 * 1.01);
    EXPECT_LT((r.trajectory.velocity(0.0) - v0).norm(), 1e-6);  // starts from the start state
  }
}

// The drone flies along y = 0 at the cruise speed and a person stands on its line 1.5 m
// ahead, just starting to walk away from it (+y, 1 m/s). Time-aligned, the person will have
// left when the drone gets there; but a person may stop or turn in place at any moment, and
// the swept check (ours) keeps every point between where it is and where it would be. A person
// who walks away 1 m beside the line is clear in both (the check radius is 0.80 m here).
TEST(TrajectoryChecks, TheSweptCheckKeepsWhereAPersonMayStop) {
  VigoPlannerConfig cfg = plusConfig();
  const BsplineTrajectory traj(initial(Vec3(0, 0, 1), Vec3(4, 0, 1), cfg), cfg.knot_interval_s);
  DynamicObstacle on_line;
  on_line.position = Vec3(1.5, 0.0, 0.9);
  on_line.velocity = Vec3(0.0, 1.0, 0.0);
  on_line.size = Vec3(0.5, 0.5, 1.8);
  DynamicObstacle beside = on_line;
  beside.position.y() = 1.0;
  ReguideConfig c = cfg.optimizer;
  c.dynamic_check_horizon_s = 3.0;
  c.dynamic_check = DynamicCheckMode::kPredicted;
  EXPECT_FALSE(TrajectoryChecks::dynamicCollision(traj, {on_line}, c, 0.0));
  EXPECT_FALSE(TrajectoryChecks::dynamicCollision(traj, {beside}, c, 0.0));
  c.dynamic_check = DynamicCheckMode::kSwept;
  EXPECT_TRUE(TrajectoryChecks::dynamicCollision(traj, {on_line}, c, 0.0));
  EXPECT_FALSE(TrajectoryChecks::dynamicCollision(traj, {beside}, c, 0.0));
  // A person at rest: swept and current agree.
  on_line.velocity.setZero();
  EXPECT_TRUE(TrajectoryChecks::dynamicCollision(traj, {on_line}, c, 0.0));
}

TEST(ReguideOptimizer, BlockedProblemFailsWithAReason) {
  GridMap map(Vec3(-2, -6, 0), Vec3(16, 12, 3), 0.1, 0.3);
  map.addBox(Box3{Vec3(4, 0, 1.5), Vec3(0.4, 12.0, 3.0)});  // wall across the whole map
  VigoPlannerConfig cfg = defaultConfig();
  const ControlPoints init = initial(Vec3(0, 0, 1), Vec3(7, 0, 1), cfg);
  const ReguideResult r =
      ReguideOptimizer(cfg.optimizer).optimize(init, cfg.knot_interval_s, map, {});
  EXPECT_FALSE(r.success);
  EXPECT_FALSE(r.failure.empty());
}

}  // namespace
}  // namespace vigo
