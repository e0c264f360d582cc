// The EGO-style planner in closed loop on synthetic maps: a small kinematic loop calls tick()
// at 100 Hz and moves the vehicle exactly along setpoint() (ideal tracking). Pillar field to
// the goal, emergency stop in front of a wall that appears, configuration errors, determinism.
#include <gtest/gtest.h>

#include <functional>
#include <memory>

#include "core/config.h"
#include "grid_map.h"
#include "planning/ego_planner.h"

namespace vigo {
namespace {

using testing::GridMap;

// A map view whose geometry the test can swap mid-flight.
class SwitchableMap : public StaticMapView {
 public:
  explicit SwitchableMap(const StaticMapView* m) : active_(m) {}
  void set(const StaticMapView* m) { active_ = m; }
  double resolution() const override { return active_->resolution(); }
  bool isInflatedOccupied(const Vec3& p) const override { return active_->isInflatedOccupied(p); }
  bool isOccupied(const Vec3& p) const override { return active_->isOccupied(p); }
  bool isUnknown(const Vec3& p) const override { return active_->isUnknown(p); }

 private:
  const StaticMapView* active_;
};

struct Step {
  double t;
  std::optional<Setpoint> sp;
  Vec3 position;
};

// Ideal tracking: the state at t + 0.01 is the setpoint for that time; no setpoint = hold.
std::vector<Step> fly(Planner* planner, const StaticMapView& map, const Vec3& start,
                      const Vec3& goal, double t_max,
                      const std::function<void(double, const VehicleState&)>& hook = {}) {
  VehicleState s;
  s.position = start;
  planner->reset(s, goal);
  std::vector<Step> steps;
  const int n = static_cast<int>(t_max / 0.01);
  for (int k = 0; k < n; ++k) {
    const double t = k * 0.01;
    s.time_s = t;
    if (hook) hook(t, s);
    PlannerInput in;
    in.time_s = t;
    in.state = s;
    in.map = &map;
    in.goal = goal;
    planner->tick(in);
    const auto sp = planner->setpoint(t + 0.01);
    if (sp) {
      s.position = sp->position;
      s.velocity = sp->velocity;
      s.acceleration = sp->acceleration;
      s.attitude = Quat(Eigen::AngleAxisd(sp->yaw, Vec3::UnitZ()));
    } else {
      s.velocity.setZero();
      s.acceleration.setZero();
    }
    steps.push_back(Step{t + 0.01, sp, s.position});
    if ((s.position - goal).norm() < 0.1 && s.velocity.norm() < 0.05) break;
  }
  return steps;
}

void addPillarField(GridMap* map) {
  const Vec2 pillars[] = {{3.0, 0.2},  {4.5, -1.2}, {5.0, 1.3},   {6.5, -0.1}, {8.0, 1.0},
                          {8.5, -1.4}, {10.0, 0.3}, {11.5, -0.9}, {12.0, 1.5}};
  for (const Vec2& c : pillars) map->addCylinder(c, 0.3, 0.0, 3.0);
}

TEST(EgoPlanner, FliesThroughAPillarFieldToTheGoalWithoutEnteringObstacles) {
  GridMap map(Vec3(-2, -4, 0), Vec3(18, 8, 3), 0.1, 0.25);
  addPillarField(&map);
  EgoPlanner planner{EgoPlannerConfig{}};
  const Vec3 goal(14.0, 0.0, 1.0);
  const auto steps = fly(&planner, map, Vec3(0, 0, 1), goal, 30.0);
  ASSERT_FALSE(steps.empty());
  EXPECT_LT((steps.back().position - goal).norm(), 0.1)
      << planner.lastFailure() << " state " << egoFsmStateName(planner.state()) << " t "
      << steps.back().t << " at " << steps.back().position.transpose();
  for (const Step& s : steps) ASSERT_FALSE(map.isInflatedOccupied(s.position)) << "t = " << s.t;
  EXPECT_GT(planner.stats().replans, 3);  // every 1.5 m travelled
  EXPECT_EQ(planner.emergencyStops(), 0);
  EXPECT_NE(planner.state(), EgoFsmState::kEmergencyStop);
  // The commanded speed respects the limit (per-axis limit, norm within sqrt(3) of it).
  double v_max = 0.0;
  for (const Step& s : steps)
    if (s.sp) v_max = std::max(v_max, s.sp->velocity.cwiseAbs().maxCoeff());
  EXPECT_LT(v_max, 1.5 * 1.2);
}

TEST(EgoPlanner, StopsInFrontOfAWallThatAppearsAndResumesWhenItIsGone) {
  // A corridor along x; mid-flight a wall closes it 1.3 m ahead of the vehicle.
  const Vec3 origin(-2, -2, 0), extent(26, 4, 3);
  auto corridor = [&](GridMap* m) {
    m->addBox(Box3{Vec3(11, 1.6, 1.5), Vec3(26, 0.2, 3.0)});
    m->addBox(Box3{Vec3(11, -1.6, 1.5), Vec3(26, 0.2, 3.0)});
  };
  GridMap open_map(origin, extent, 0.1, 0.25);
  corridor(&open_map);
  std::unique_ptr<GridMap> walled;
  SwitchableMap map(&open_map);
  EgoPlanner planner{EgoPlannerConfig{}};
  const Vec3 goal(20.0, 0.0, 1.0);
  double wall_x = 0.0, appear_t = -1.0, remove_t = -1.0;
  const auto steps =
      fly(&planner, map, Vec3(0, 0, 1), goal, 40.0, [&](double t, const VehicleState& s) {
        if (appear_t < 0.0 && s.position.x() > 6.0) {
          appear_t = t;
          wall_x = s.position.x() + 1.3;
          walled = std::make_unique<GridMap>(origin, extent, 0.1, 0.25);
          corridor(walled.get());
          walled->addBox(Box3{Vec3(wall_x, 0, 1.5), Vec3(0.2, 3.4, 3.0)});
          map.set(walled.get());
        }
        if (appear_t >= 0.0 && remove_t < 0.0 && t > appear_t + 1.5) {
          remove_t = t;
          map.set(&open_map);
        }
      });
  ASSERT_GT(appear_t, 0.0);
  ASSERT_GT(remove_t, 0.0);
  EXPECT_GE(planner.emergencyStops(), 1);
  // While the wall stands: after the stop command every setpoint is the stop position at
  // zero velocity, or none (holding); the vehicle never reaches the wall.
  bool stopped = false;
  Vec3 stop_pos = Vec3::Zero();
  for (const Step& s : steps) {
    if (s.t <= appear_t) continue;
    if (s.t > remove_t) break;
    ASSERT_LT(s.position.x(), wall_x - 0.1 - 0.25) << "t = " << s.t;
    if (!stopped && s.sp && s.sp->velocity.norm() == 0.0) {
      stopped = true;
      stop_pos = s.sp->position;
    }
    if (stopped) {
      if (s.sp) {
        EXPECT_EQ(s.sp->velocity.norm(), 0.0) << "t = " << s.t;
        EXPECT_LT((s.sp->position - stop_pos).norm(), 1e-9) << "t = " << s.t;
      }
      EXPECT_LT((s.position - stop_pos).norm(), 1e-9);
    }
  }
  EXPECT_TRUE(stopped);
  // Still blocked for a while: the planner fails and reports no setpoint (freeze-counting).
  bool held = false;
  for (const Step& s : steps)
    if (s.t > appear_t + 0.5 && s.t < remove_t && !s.sp) held = true;
  EXPECT_TRUE(held);
  // Then it resumes and reaches the goal.
  EXPECT_LT((steps.back().position - goal).norm(), 0.1) << planner.lastFailure();
  EXPECT_GT(planner.stats().failures, 0);
}

TEST(EgoPlanner, UnknownConfigKeyIsAConfigError) {
  const ConfigNode bad =
      parseConfigText("type: ego\nmanager: {planning_horizon: 7.5, bogus: 1}\n", "bad.yaml");
  EXPECT_THROW(makeEgoPlanner(bad), ConfigError);
  const ConfigNode bad_top = parseConfigText("type: ego\nlambda_smooth: 1.0\n", "bad_top.yaml");
  EXPECT_THROW(makeEgoPlanner(bad_top), ConfigError);
  const ConfigNode ok =
      parseConfigText("type: ego\noptimization: {lambda_collision: 0.5}\n", "ok.yaml");
  EXPECT_NE(makeEgoPlanner(ok), nullptr);
}

TEST(EgoPlanner, MethodFileLoadsWithTheReleasedDefaults) {
  const ConfigNode root = loadConfigFile(std::string(VIGO_SOURCE_DIR) + "/configs/ego.yaml");
  root.expectKeys({"description", "planner", "perception"});
  EXPECT_EQ(root.at("planner").getString("type"), "ego");
  EXPECT_EQ(root.at("perception").getString("mode"), "map_only");
  const EgoPlannerConfig c = EgoPlannerConfig::fromConfig(root.at("planner"));
  EXPECT_DOUBLE_EQ(c.max_vel, 1.5);
  EXPECT_DOUBLE_EQ(c.max_acc, 2.0);
  EXPECT_DOUBLE_EQ(c.control_points_distance, 0.4);
  EXPECT_NEAR(c.knotSpan(), 0.4 / 1.5 * 1.2, 1e-12);
  EXPECT_DOUBLE_EQ(c.planning_horizon, 7.5);
  EXPECT_DOUBLE_EQ(c.optimizer.lambda_collision, 0.5);
  EXPECT_DOUBLE_EQ(c.optimizer.dist0, 0.5);
  EXPECT_EQ(c.optimizer.lbfgs_memory, 16);
  EXPECT_FALSE(c.optimizer.astar.planar);
}

// Every value of the struct's defaults is the one configs/ego.yaml states, except the A*
// search: EgoOptimizerConfig::astar is the shared AstarConfig, whose defaults are ViGO's
// guide-point search (configs/vigo.yaml); ego.yaml sets EGO's own (3D, larger bounds).
TEST(EgoPlanner, StructDefaultsAreEgoYaml) {
  const ConfigNode root = loadConfigFile(std::string(VIGO_SOURCE_DIR) + "/configs/ego.yaml");
  const EgoPlannerConfig y = EgoPlannerConfig::fromConfig(root.at("planner"));
  const EgoPlannerConfig d;
#define EGO_EXPECT_DEFAULT(field) EXPECT_EQ(d.field, y.field) << #field
  EGO_EXPECT_DEFAULT(seed);
  EGO_EXPECT_DEFAULT(max_vel);
  EGO_EXPECT_DEFAULT(max_acc);
  EGO_EXPECT_DEFAULT(control_points_distance);
  EGO_EXPECT_DEFAULT(knot_span_factor);
  EGO_EXPECT_DEFAULT(planning_horizon);
  EGO_EXPECT_DEFAULT(feasibility_tolerance);
  EGO_EXPECT_DEFAULT(min_target_distance);
  EGO_EXPECT_DEFAULT(thresh_replan_m);
  EGO_EXPECT_DEFAULT(thresh_no_replan_m);
  EGO_EXPECT_DEFAULT(emergency_time_s);
  EGO_EXPECT_DEFAULT(safety_check_period_s);
  EGO_EXPECT_DEFAULT(safety_check_step_s);
  EGO_EXPECT_DEFAULT(stop_speed_mps);
  EGO_EXPECT_DEFAULT(flight_height_m);
  EGO_EXPECT_DEFAULT(goal_reached_tolerance_m);
  EGO_EXPECT_DEFAULT(virtual_ground_m);
  EGO_EXPECT_DEFAULT(virtual_ceil_m);
  EGO_EXPECT_DEFAULT(time_forward_s);
  EGO_EXPECT_DEFAULT(yaw_rate_max_radps);
  EGO_EXPECT_DEFAULT(yaw_step_s);
  EGO_EXPECT_DEFAULT(yaw_min_distance_m);
  EGO_EXPECT_DEFAULT(trajectory_sample_step_s);
  EGO_EXPECT_DEFAULT(optimizer.max_vel);
  EGO_EXPECT_DEFAULT(optimizer.max_acc);
  EGO_EXPECT_DEFAULT(optimizer.lambda_smooth);
  EGO_EXPECT_DEFAULT(optimizer.lambda_collision);
  EGO_EXPECT_DEFAULT(optimizer.lambda_feasibility);
  EGO_EXPECT_DEFAULT(optimizer.lambda_fitness);
  EGO_EXPECT_DEFAULT(optimizer.dist0);
  EGO_EXPECT_DEFAULT(optimizer.fit_a2);
  EGO_EXPECT_DEFAULT(optimizer.fit_b2);
  EGO_EXPECT_DEFAULT(optimizer.feasibility_tolerance);
  EGO_EXPECT_DEFAULT(optimizer.lbfgs_memory);
  EGO_EXPECT_DEFAULT(optimizer.lbfgs_max_iterations);
  EGO_EXPECT_DEFAULT(optimizer.rebound_g_epsilon);
  EGO_EXPECT_DEFAULT(optimizer.refine_g_epsilon);
  EGO_EXPECT_DEFAULT(optimizer.lbfgs_max_linesearch);
  EGO_EXPECT_DEFAULT(optimizer.max_rebounds);
  EGO_EXPECT_DEFAULT(optimizer.max_restarts);
  EGO_EXPECT_DEFAULT(optimizer.rebound_min_evaluations);
  EGO_EXPECT_DEFAULT(optimizer.rebound_max_smoothness_per_point);
  EGO_EXPECT_DEFAULT(optimizer.astar.search_margin_m);
  EGO_EXPECT_DEFAULT(optimizer.astar.min_height_m);
  EGO_EXPECT_DEFAULT(optimizer.astar.max_height_m);
#undef EGO_EXPECT_DEFAULT
  // The A* bounds and connectivity are EGO's own in ego.yaml (see above).
  EXPECT_TRUE(d.optimizer.astar.planar);
  EXPECT_FALSE(y.optimizer.astar.planar);
  EXPECT_EQ(y.optimizer.astar.max_nodes, 100000);
  EXPECT_EQ(y.optimizer.astar.max_iterations, 100000);
}

TEST(EgoPlanner, IdenticalRunsGiveIdenticalSetpoints) {
  GridMap map(Vec3(-2, -4, 0), Vec3(18, 8, 3), 0.1, 0.25);
  addPillarField(&map);
  const Vec3 goal(14.0, 0.0, 1.0);
  EgoPlanner a{EgoPlannerConfig{}}, b{EgoPlannerConfig{}};
  const auto ra = fly(&a, map, Vec3(0, 0, 1), goal, 12.0);
  const auto rb = fly(&b, map, Vec3(0, 0, 1), goal, 12.0);
  ASSERT_EQ(ra.size(), rb.size());
  for (std::size_t i = 0; i < ra.size(); ++i) {
    ASSERT_EQ(ra[i].sp.has_value(), rb[i].sp.has_value());
    if (!ra[i].sp) continue;
    ASSERT_EQ(ra[i].sp->position, rb[i].sp->position) << i;
    ASSERT_EQ(ra[i].sp->velocity, rb[i].sp->velocity) << i;
    ASSERT_EQ(ra[i].sp->yaw, rb[i].sp->yaw) << i;
  }
  EXPECT_EQ(a.stats().replans, b.stats().replans);
}

}  // namespace
}  // namespace vigo
