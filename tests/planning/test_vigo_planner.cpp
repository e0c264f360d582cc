// ViGO navigation end to end on synthetic maps with an ideal kinematic loop, and its config.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <utility>

#include "core/rng.h"
#include "grid_map.h"
#include "planning/vigo_planner.h"
#include "shipped_methods.h"

namespace vigo {
namespace {

using testing::GridMap;

// The planner sections of configs/vigo.yaml (the paper's method) and of vigo_plus.yaml (with
// our options, which the tests of those options use).
ConfigNode vigoYaml() { return testing::shippedPlannerYaml("vigo"); }
ConfigNode vigoPlusYaml() { return testing::shippedPlannerYaml("vigo_plus"); }

struct Pillar {
  Vec2 c;
  double r;
};

// Seeded pillar field between x = 3 and x = 12, none on the start or the goal.
std::vector<Pillar> pillarField(std::uint64_t seed, int count) {
  Rng rng(seed);
  std::vector<Pillar> out;
  for (int tries = 0; tries < 2000 && static_cast<int>(out.size()) < count; ++tries) {
    const Pillar p{Vec2(rng.uniform(3.0, 12.0), rng.uniform(-3.5, 3.5)), rng.uniform(0.15, 0.35)};
    bool ok = true;
    for (const Pillar& q : out) ok = ok && (p.c - q.c).norm() > p.r + q.r + 1.3;
    if (ok) out.push_back(p);
  }
  return out;
}

struct Outcome {
  bool reached{false};
  bool entered_inflation{false};
  double min_person_distance{1e9};
  double max_yaw_step{0.0};
  std::vector<Vec3> flown;
  int replans{0};
  int failures{0};
};

// Ideal kinematic loop: tick at 100 Hz, then put the vehicle on the setpoint (hold if none).
// People are in the planner's obstacle list until visible_until_s (then out of the camera's
// view), and move on regardless.
Outcome fly(Planner& planner, const GridMap& map, const Vec3& start, const Vec3& goal,
            const std::vector<DynamicObstacle>& people, double time_limit_s,
            double visible_until_s = 1e9) {
  Outcome out;
  VehicleState state;
  state.position = start;
  planner.reset(state, goal);
  double last_yaw = 0.0;
  bool have_yaw = false;
  const int steps = static_cast<int>(time_limit_s / 0.01);
  for (int k = 0; k <= steps; ++k) {
    const double t = 0.01 * k;
    state.time_s = t;
    PlannerInput in;
    in.time_s = t;
    in.state = state;
    in.map = &map;
    in.goal = goal;
    for (DynamicObstacle o : people) {
      o.position += o.velocity * t;
      if (t < visible_until_s) in.obstacles.push_back(o);
      out.min_person_distance =
          std::min(out.min_person_distance, (state.position - o.position).head<2>().norm());
    }
    planner.tick(in);
    const auto sp = planner.setpoint(t + 0.01);
    if (sp) {
      state.position = sp->position;
      state.velocity = sp->velocity;
      state.acceleration = sp->acceleration;
      state.attitude = Quat(Eigen::AngleAxisd(sp->yaw, Vec3::UnitZ()));
      if (have_yaw)
        out.max_yaw_step =
            std::max(out.max_yaw_step, std::abs(std::remainder(sp->yaw - last_yaw, 2 * M_PI)));
      last_yaw = sp->yaw;
      have_yaw = true;
    } else {
      state.velocity.setZero();
      state.acceleration.setZero();
    }
    out.flown.push_back(state.position);
    out.entered_inflation = out.entered_inflation || map.isInflatedOccupied(state.position);
    if ((state.position - goal).norm() < 0.2) {
      out.reached = true;
      break;
    }
  }
  out.replans = planner.stats().replans;
  out.failures = planner.stats().failures;
  return out;
}

GridMap forestMap(const std::vector<Pillar>& pillars) {
  GridMap map(Vec3(-3, -6, 0), Vec3(22, 12, 3), 0.1, 0.3);
  for (const Pillar& p : pillars) map.addCylinder(p.c, p.r, 0.0, 3.0);
  return map;
}

// A person-sized moving obstacle (0.5 x 0.5 x 1.8 m) centred at `position`.
DynamicObstacle person(int id, const Vec3& position, const Vec3& velocity) {
  DynamicObstacle o;
  o.id = id;
  o.position = position;
  o.velocity = velocity;
  o.size = Vec3(0.5, 0.5, 1.8);
  return o;
}

TEST(VigoPlanner, ReachesAGoal15mAwayThroughPillars) {
  const auto planner = makeVigoPlanner(vigoYaml());
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const GridMap map = forestMap(pillarField(seed, 18));
    const Outcome o = fly(*planner, map, Vec3(0, 0, 1), Vec3(15, 0, 1), {}, 40.0);
    EXPECT_TRUE(o.reached) << "seed " << seed << ": " << planner->lastFailure() << " at "
                           << o.flown.back().transpose() << " replans " << o.replans << " failures "
                           << o.failures;
    EXPECT_FALSE(o.entered_inflation) << "seed " << seed;
    EXPECT_GT(o.replans, 50);
    // Yaw is rate-limited (1.5 rad/s -> 0.015 rad per 10 ms tick, plus interpolation slack).
    EXPECT_LT(o.max_yaw_step, 0.02);
  }
}

// The paper's method at the authors' walking speed (0.5 m/s), ours also at 1 m/s. (The paper's
// method at 1 m/s comes within ~0.47 m: its collision check compares the trajectory with the
// person's current position only, so the re-guide loop never raises the dynamic weight while
// the crossing is still ahead, and the soft cone cost alone leaves the trajectory in the cone.)
TEST(VigoPlanner, AvoidsAPersonWalkingAcross) {
  const GridMap map = forestMap({});
  for (const double speed : {0.5, 1.0}) {
    for (const char* method : {"vigo", "vigo_plus"}) {
      if (speed > 0.5 && std::string(method) == "vigo") continue;
      const auto planner = makeVigoPlanner(testing::shippedPlannerYaml(method));
      const DynamicObstacle walker = person(1, Vec3(5.0, -3.0 * speed, 0.9), Vec3(0.0, speed, 0.0));
      const Outcome o = fly(*planner, map, Vec3(0, 0, 1), Vec3(10, 0, 1), {walker}, 30.0);
      std::printf("%s, person at %.1f m/s: closest %.2f m\n", method, speed, o.min_person_distance);
      EXPECT_TRUE(o.reached) << method << ": " << planner->lastFailure();
      // Person half-diagonal 0.35 m plus the vehicle's 0.25 m.
      EXPECT_GT(o.min_person_distance, 0.6) << method << " at " << speed << " m/s";
    }
  }
}

// Free space, ideal vehicle: the drone must get up to speed at once and fly near the cruise
// speed (slow flights keep it in people's crossing lanes), within the shared limits. Along an
// axis and diagonally (the limits hold on the norm, not per axis).
TEST(VigoPlanner, FliesNearCruiseSpeedInFreeSpaceWithinTheLimits) {
  const auto planner = makeVigoPlanner(vigoYaml());
  const VigoPlannerConfig cfg = VigoPlannerConfig::fromConfig(vigoYaml());
  const GridMap map = forestMap({});
  const double d = 10.0 / std::sqrt(2.0);
  for (const auto& [start, goal] :
       {std::pair{Vec3(0, 0, 1), Vec3(10, 0, 1)}, std::pair{Vec3(0, -5, 1), Vec3(d, d - 5, 1)}}) {
    const Outcome o = fly(*planner, map, start, goal, {}, 30.0);
    ASSERT_TRUE(o.reached) << planner->lastFailure();
    const double flight_s = 0.01 * static_cast<double>(o.flown.size());
    double v_peak = 0.0, a_peak = 0.0, t_1mps = -1.0;
    std::vector<Vec3> v;
    for (std::size_t i = 1; i < o.flown.size(); ++i)
      v.push_back((o.flown[i] - o.flown[i - 1]) / 0.01);
    for (std::size_t i = 0; i < v.size(); ++i) {
      v_peak = std::max(v_peak, v[i].norm());
      if (t_1mps < 0.0 && v[i].norm() >= 1.0) t_1mps = 0.01 * static_cast<double>(i + 1);
      // Acceleration over 0.1 s windows (finite differences of positions are noisy at 10 ms).
      if (i >= 10) a_peak = std::max(a_peak, (v[i] - v[i - 10]).norm() / 0.1);
    }
    std::printf(
        "to %.2f %.2f: flight %.2f s, 1 m/s after %.2f s, peak speed %.3f m/s, peak acc %.3f "
        "m/s^2\n",
        goal.x(), goal.y(), flight_s, t_1mps, v_peak, a_peak);
    // 10 m at 1.5 m/s is 6.7 s; speeding up and slowing down at a_max adds ~0.75 s.
    EXPECT_LT(flight_s, 9.0);
    EXPECT_GT(t_1mps, 0.0);
    EXPECT_LT(t_1mps, 1.2);
    EXPECT_LE(v_peak, cfg.v_max_mps * 1.02);
    EXPECT_LE(a_peak, cfg.a_max_mps2 * 1.05);
  }
}

TEST(VigoPlanner, IsDeterministic) {
  const GridMap map = forestMap(pillarField(7, 18));
  const auto a = makeVigoPlanner(vigoYaml());
  const auto b = makeVigoPlanner(vigoYaml());
  const Outcome oa = fly(*a, map, Vec3(0, 0, 1), Vec3(15, 0, 1), {}, 20.0);
  const Outcome ob = fly(*b, map, Vec3(0, 0, 1), Vec3(15, 0, 1), {}, 20.0);
  ASSERT_EQ(oa.flown.size(), ob.flown.size());
  for (std::size_t i = 0; i < oa.flown.size(); ++i) ASSERT_EQ(oa.flown[i], ob.flown[i]) << i;
}

// One tick of `planner` at rest at (0, 0, 1), facing +x, its goal (8, 0, 1), with `people` as
// the obstacle list; returns the input it was given (for later ticks).
PlannerInput tickOnceAtTheOrigin(VigoPlanner& planner, const StaticMapView& map,
                                 const std::vector<DynamicObstacle>& people = {}) {
  VehicleState s;
  s.position = Vec3(0, 0, 1);
  planner.reset(s, Vec3(8, 0, 1));
  PlannerInput in;
  in.state = s;
  in.map = &map;
  in.goal = Vec3(8, 0, 1);
  in.obstacles = people;
  planner.tick(in);
  return in;
}

TEST(VigoPlanner, HoldsWhenNoTrajectoryIsPossible) {
  GridMap map(Vec3(-3, -6, 0), Vec3(22, 12, 3), 0.1, 0.3);
  map.addBox(Box3{Vec3(3, 0, 1.5), Vec3(0.4, 12.0, 3.0)});  // wall across the whole map
  VigoPlanner planner(VigoPlannerConfig::fromConfig(vigoYaml()));
  PlannerInput in = tickOnceAtTheOrigin(planner, map);
  EXPECT_FALSE(planner.setpoint(0.0).has_value());
  EXPECT_EQ(planner.stats().failures, 1);
  EXPECT_FALSE(planner.lastFailure().empty());
  // Tries again once per replanning period, not at every tick.
  for (int k = 1; k <= 20; ++k) {
    in.time_s = 0.01 * k;
    planner.tick(in);
  }
  EXPECT_EQ(planner.stats().replans, 3);
}

// A 6 m shelf lies across the way, close in front of the start (the hall's goal 2): the
// straight initial path cannot be bent around its end by the guide points alone, the A*
// fallback path can. Without the fallback the drone never gets past the shelf.
TEST(VigoPlanner, FallbackPathGetsAroundALongShelf) {
  GridMap map(Vec3(-3, -8, 0), Vec3(16, 14, 3), 0.1, 0.3);
  map.addBox(Box3{Vec3(5, -1.5, 1.5), Vec3(6.0, 0.6, 3.0)});
  const Vec3 start(7, -3.5, 1), goal(3, 2, 1);
  VigoPlannerConfig with = VigoPlannerConfig::fromConfig(vigoPlusYaml());
  ASSERT_TRUE(with.fallback_astar);
  VigoPlanner planner(with);
  const Outcome out = fly(planner, map, start, goal, {}, 25.0);
  EXPECT_TRUE(out.reached) << planner.lastFailure();
  EXPECT_FALSE(out.entered_inflation);
  VigoPlannerConfig without = with;
  without.fallback_astar = false;
  without.stuck_escape_s = 0.0;  // which gets past the shelf too, by stepping away from it
  VigoPlanner plain(without);
  const Outcome stuck = fly(plain, map, start, goal, {}, 25.0);
  EXPECT_FALSE(stuck.reached);
  EXPECT_GT(stuck.failures, out.failures);
}

// The goal is walled off (no regular plan exists) and a person walks straight at the drone:
// instead of holding in its way, the planner escapes out of the predicted cone.
TEST(VigoPlanner, EscapesAPersonWalkingAtItWhenPlanningFails) {
  GridMap map(Vec3(-6, -6, 0), Vec3(22, 12, 3), 0.1, 0.3);
  map.addBox(Box3{Vec3(3, 0, 1.5), Vec3(0.4, 12.0, 3.0)});  // wall across the whole map
  const DynamicObstacle walker = person(1, Vec3(-5.0, 0.0, 0.9), Vec3(1.0, 0.0, 0.0));
  VigoPlannerConfig cfg = VigoPlannerConfig::fromConfig(vigoPlusYaml());
  VigoPlanner escaping(cfg);
  const Outcome o = fly(escaping, map, Vec3(0, 0, 1), Vec3(8, 0, 1), {walker}, 6.0);
  EXPECT_FALSE(o.reached);
  EXPECT_GT(o.min_person_distance, 0.45);
  EXPECT_GT(o.failures, 0);
  cfg.escape_directions = 0;  // the released code's behaviour: hold, and be walked into
  VigoPlanner holding(cfg);
  const Outcome h = fly(holding, map, Vec3(0, 0, 1), Vec3(8, 0, 1), {walker}, 6.0);
  EXPECT_LT(h.min_person_distance, 0.2);
}

// The vigo_plus that the dropped keys below were measured against: its field the paper's cone
// (field_shape: frustum came later). With the frustum the drone already keeps 1.5-1.8 m from
// the walkers of the trailing-copy and turned-back tests without any copy, which leaves those
// keys nothing to show.
VigoPlannerConfig vigoPlusWithTheCone() {
  VigoPlannerConfig cfg = VigoPlannerConfig::fromConfig(vigoPlusYaml());
  cfg.optimizer.field.shape = FieldShape::kCone;
  return cfg;
}

// The goal is walled off and a person walks at the drone from 1.8 m ahead at 1.5 m/s: no
// escape keeps the 0.8 m safety distance within the second it has, so every escape fails its
// dynamic check. Without the contingency (vigo_plus today) the drone holds and is walked into;
// with it (ours, navigation.contingency_clearance_m) it flies the clearest escape attempt,
// which passes closer than the safety distance but does not meet the person.
TEST(VigoPlanner, FliesTheClearestEscapeInsteadOfHoldingWhenNoneIsSafe) {
  GridMap map(Vec3(-6, -6, 0), Vec3(22, 12, 3), 0.1, 0.3);
  map.addBox(Box3{Vec3(3, 0, 1.5), Vec3(0.4, 12.0, 3.0)});  // wall across the whole map
  const DynamicObstacle walker = person(1, Vec3(1.8, 0.0, 0.9), Vec3(-1.5, 0.0, 0.0));
  VigoPlannerConfig cfg = vigoPlusWithTheCone();
  ASSERT_EQ(cfg.contingency_clearance_m, 0.0);
  VigoPlanner holding(cfg);
  const Outcome h = fly(holding, map, Vec3(0, 0, 1), Vec3(8, 0, 1), {walker}, 3.0);
  EXPECT_LT(h.min_person_distance, 0.1);
  cfg.contingency_clearance_m = 1.0;
  VigoPlanner moving(cfg);
  const Outcome m = fly(moving, map, Vec3(0, 0, 1), Vec3(8, 0, 1), {walker}, 3.0);
  EXPECT_GT(m.min_person_distance, 0.5);  // centre to centre: the half widths are 0.25 each
  EXPECT_GT(m.failures, 0);
  std::printf("holding %.2f m, contingency %.2f m\n", h.min_person_distance, m.min_person_distance);
}

// One planning call from (0, 0, 1) facing +x toward (8, 0, 1), which fails; the bearing (deg,
// from the +x heading) of the end of the escape the planner flies instead, NaN without one.
double firstEscapeBearing(const VigoPlannerConfig& cfg, const StaticMapView& map,
                          const std::vector<DynamicObstacle>& people) {
  VigoPlanner planner(cfg);
  tickOnceAtTheOrigin(planner, map, people);
  EXPECT_GT(planner.stats().failures, 0);
  const auto& traj = planner.trajectory();
  if (!traj) return std::nan("");
  const Vec3 d = traj->position(traj->duration()) - Vec3(0, 0, 1);
  return std::abs(std::atan2(d.y(), d.x())) * 180.0 / M_PI;
}

// Two people walking at the drone from ahead, one on each side of its way.
std::vector<DynamicObstacle> twoPeopleAhead() {
  std::vector<DynamicObstacle> people(2);
  for (int k = 0; k < 2; ++k)
    people[k] = person(k, Vec3(2.2, k == 0 ? 1.2 : -1.2, 0.9), Vec3(-1.0, 0.0, 0.0));
  return people;
}

// The goal is walled off and two people walk at the drone from ahead, one on each side of
// its way: the clearest escape by predicted clearance is straight back, where the camera does
// not look (a person walking up from behind would not be in the obstacle list). With
// escape_max_bearing_deg (ours) only directions within that angle of the heading are tried.
TEST(VigoPlanner, EscapesOnlyWithinTheBearingLimitOfItsHeading) {
  GridMap map(Vec3(-6, -6, 0), Vec3(22, 12, 3), 0.1, 0.3);
  map.addBox(Box3{Vec3(3, 0, 1.5), Vec3(0.4, 12.0, 3.0)});  // wall across the whole map
  auto escapeBearing = [&](double max_bearing_deg) {
    VigoPlannerConfig cfg = VigoPlannerConfig::fromConfig(vigoPlusYaml());
    cfg.escape_max_bearing_deg = max_bearing_deg;
    return firstEscapeBearing(cfg, map, twoPeopleAhead());
  };
  const double all = escapeBearing(180.0);
  EXPECT_GT(all, 100.0);  // unlimited: backwards, away from both cones
  const double limited = escapeBearing(100.0);
  EXPECT_TRUE(std::isnan(limited) || limited <= 100.0 + 1e-6) << limited;
  EXPECT_EQ(VigoPlannerConfig::fromConfig(vigoPlusYaml()).escape_max_bearing_deg, 100.0);
}

// The drone rests 0.1 m below the inflation of a small blob (a remnant of a person in the
// map, as in crowd.yaml corridor run 0 goal 7), its goal 0.9 m away beyond the blob's corner.
// Every replan fails with a static collision there, and with no moving obstacle near the
// escape never runs: without stuck_escape_s (ours) the drone hovers to the time limit; with
// it, it steps away after a second at rest and then reaches the goal.
TEST(VigoPlanner, StepsAwayWhenEveryReplanFailsAtRest) {
  GridMap map(Vec3(-6, -6, 0), Vec3(12, 12, 3), 0.1, 0.3);
  map.addBox(Box3{Vec3(-0.05, 0.45, 1.0), Vec3(0.1, 0.1, 0.1)});
  const Vec3 start(0, 0, 1), goal(0.7, 0.66, 1);
  VigoPlannerConfig cfg = VigoPlannerConfig::fromConfig(vigoPlusYaml());
  cfg.stuck_escape_s = 0.0;
  VigoPlanner waiting(cfg);
  const Outcome w = fly(waiting, map, start, goal, {}, 8.0);
  cfg.stuck_escape_s = 1.0;
  VigoPlanner stepping(cfg);
  const Outcome s = fly(stepping, map, start, goal, {}, 8.0);
  std::printf("waiting: %d of %d replans failed; stepping away: %d of %d\n", w.failures, w.replans,
              s.failures, s.replans);
  EXPECT_FALSE(w.reached);
  EXPECT_TRUE(s.reached);
  EXPECT_FALSE(s.entered_inflation);
}

// escape_retreat_m (ours): the drone flies down a corridor 1.8 m wide toward a person walking
// at it. Every escape within vigo_plus's 100 deg of the heading meets a wall or the person:
// without the key the drone holds and is walked into; with it, it backs away the way it came.
TEST(VigoPlanner, BacksAwayTheWayItCame) {
  GridMap map(Vec3(-10, -3, 0), Vec3(20, 6, 3), 0.1, 0.3);
  map.addBox(Box3{Vec3(0, 1.0, 1.5), Vec3(20, 0.2, 3.0)});
  map.addBox(Box3{Vec3(0, -1.0, 1.5), Vec3(20, 0.2, 3.0)});
  const Vec3 start(-6, 0, 1), goal(6, 0, 1);
  const std::vector<DynamicObstacle> people{person(1, Vec3(3, 0, 0.9), Vec3(-1, 0, 0))};
  auto closest = [&](double retreat_m) {
    VigoPlannerConfig cfg = VigoPlannerConfig::fromConfig(vigoPlusYaml());
    cfg.escape_retreat_m = retreat_m;
    VigoPlanner planner(cfg);
    const Outcome o = fly(planner, map, start, goal, people, 8.0);
    EXPECT_FALSE(o.entered_inflation);
    return o.min_person_distance;
  };
  const double holding = closest(0.0), backing = closest(3.0);
  std::printf("closest to the person: %.2f m holding, %.2f m backing away\n", holding, backing);
  EXPECT_LT(holding, 0.5);  // centres: the footprints touch
  EXPECT_GT(backing, 0.9);
}

// `base` with the space where `unseen` holds never observed.
class PartlyUnseen : public StaticMapView {
 public:
  PartlyUnseen(const GridMap& base, std::function<bool(const Vec3&)> unseen)
      : base_(base), unseen_(std::move(unseen)) {}
  double resolution() const override { return base_.resolution(); }
  bool isInflatedOccupied(const Vec3& p) const override { return base_.isInflatedOccupied(p); }
  bool isOccupied(const Vec3& p) const override { return base_.isOccupied(p); }
  bool isUnknown(const Vec3& p) const override { return unseen_(p); }

 private:
  const GridMap& base_;
  std::function<bool(const Vec3&)> unseen_;
};

// A map whose space behind the drone's start (x < -0.3) was never observed.
PartlyUnseen unseenBehind(const GridMap& base) {
  return PartlyUnseen(base, [](const Vec3& p) { return p.x() < -0.3; });
}

// escape_seen_first (ours): the same two people as above, every direction allowed. The
// clearest escape is straight back; where the map has never seen the space behind the drone,
// the planner escapes through seen space instead (or holds), not backwards into the unseen.
TEST(VigoPlanner, EscapesThroughSeenSpaceFirst) {
  GridMap grid(Vec3(-6, -6, 0), Vec3(22, 12, 3), 0.1, 0.3);
  grid.addBox(Box3{Vec3(3, 0, 1.5), Vec3(0.4, 12.0, 3.0)});  // wall across the whole map
  const PartlyUnseen map = unseenBehind(grid);
  auto escapeBearing = [&](bool seen_first) {
    VigoPlannerConfig cfg = VigoPlannerConfig::fromConfig(vigoPlusYaml());
    cfg.escape_max_bearing_deg = 180.0;
    cfg.escape_seen_first = seen_first;
    return firstEscapeBearing(cfg, map, twoPeopleAhead());
  };
  EXPECT_GT(escapeBearing(false), 100.0);
  const double seen = escapeBearing(true);
  EXPECT_TRUE(std::isnan(seen) || seen <= 95.0) << seen;
}

// Degrees between the heading and the direction of travel at the end of the escape that the
// first tick of a planner with `cfg` flies from (0, 0, 1) toward (8, 0, 1) past the two people
// ahead (NaN: none).
double escapeHeadingOff(const VigoPlannerConfig& cfg, const StaticMapView& map) {
  VigoPlanner planner(cfg);
  tickOnceAtTheOrigin(planner, map, twoPeopleAhead());
  const auto& traj = planner.trajectory();
  if (!traj) return std::nan("");
  const double t = 0.95 * traj->duration();
  const Vec3 v = traj->velocity(t);
  const double off = std::remainder(planner.setpoint(t)->yaw - std::atan2(v.y(), v.x()), 2 * M_PI);
  return std::abs(off) * 180.0 / M_PI;
}

// escape_looks_ahead (ours): the same two people, every direction allowed, so the drone
// escapes straight back. Without the key the keep in view holds the camera on the people it
// flees, at the keep's largest turn; with it the heading turns (within the yaw-rate limit)
// to face the escape's way.
TEST(VigoPlanner, FliesAnEscapeFacingItsWay) {
  GridMap map(Vec3(-6, -6, 0), Vec3(22, 12, 3), 0.1, 0.3);
  map.addBox(Box3{Vec3(3, 0, 1.5), Vec3(0.4, 12.0, 3.0)});  // wall across the whole map
  const auto headingOff = [&](bool key) {
    VigoPlannerConfig cfg = VigoPlannerConfig::fromConfig(vigoPlusYaml());
    cfg.escape_max_bearing_deg = 180.0;
    cfg.escape_looks_ahead = key;
    return escapeHeadingOff(cfg, map);
  };
  // 37 deg with the key (still turning at 1.5 rad/s), the keep's full 60 deg without.
  const double facing = headingOff(true), keeping = headingOff(false);
  EXPECT_GT(keeping, 55.0);
  EXPECT_LT(facing, keeping - 15.0);
}

// unseen_escape_looks_ahead (ours): the same escape, straight back. Where the map has observed
// the space behind the drone the keep still holds the camera on the people it flees; where it
// has not, the heading turns to face the way, so that the camera sees what the escape flies
// into (every way allowed and ranked alike here: escape_seen_first off).
TEST(VigoPlanner, FacesAnEscapeThroughUnseenSpace) {
  GridMap grid(Vec3(-6, -6, 0), Vec3(22, 12, 3), 0.1, 0.3);
  grid.addBox(Box3{Vec3(3, 0, 1.5), Vec3(0.4, 12.0, 3.0)});  // wall across the whole map
  const PartlyUnseen unseen_behind = unseenBehind(grid);
  const auto headingOff = [&](const StaticMapView& map, bool key) {
    VigoPlannerConfig cfg = VigoPlannerConfig::fromConfig(vigoPlusYaml());
    cfg.escape_max_bearing_deg = 180.0;
    cfg.escape_seen_first = false;
    cfg.unseen_escape_looks_ahead = key;
    return escapeHeadingOff(cfg, map);
  };
  const double seen_way = headingOff(grid, true);
  const double unseen_without = headingOff(unseen_behind, false);
  const double unseen_with = headingOff(unseen_behind, true);
  std::printf("heading off the way: seen way %.0f deg; unseen way %.0f deg without, %.0f with\n",
              seen_way, unseen_without, unseen_with);
  EXPECT_GT(seen_way, 55.0);
  EXPECT_GT(unseen_without, 55.0);
  EXPECT_LT(unseen_with, unseen_without - 15.0);
}

// hull_margin_m (ours): a wall beside the way, its face 0.33 m from the straight line. The
// plan moves off it to clear the inflation; with the margin it clears the hull's corner at
// any yaw (its half-diagonal, 0.354 m), and more than without.
TEST(VigoPlanner, ClearsAWallByTheHullsHalfDiagonalWithTheMargin) {
  GridMap map(Vec3(-3, -6, 0), Vec3(22, 12, 3), 0.1, 0.3);
  map.addBox(Box3{Vec3(4.0, 0.83, 1.5), Vec3(4.0, 1.0, 3.0)});  // face at y = 0.33
  const auto clearance = [&](double margin) {
    VigoPlannerConfig cfg = VigoPlannerConfig::fromConfig(vigoPlusYaml());
    cfg.hull_margin_m = margin;
    VigoPlanner planner(cfg);
    const Outcome o = fly(planner, map, Vec3(0, 0, 1), Vec3(8, 0, 1), {}, 20.0);
    EXPECT_TRUE(o.reached) << margin;
    double c = 1e9;
    for (const Vec3& p : o.flown)
      if (p.x() > 2.0 && p.x() < 6.0) c = std::min(c, 0.33 - p.y());
    return c;
  };
  const double without = clearance(0.0), with = clearance(0.06);
  std::printf("clearance %.3f m without the margin, %.3f m with it\n", without, with);
  EXPECT_GT(with, 0.354);
  EXPECT_GT(with, without + 0.03);
}

// hull_face_margin_m (ours): the heading nearest to the one asked for that keeps a square
// hull's extent toward a surface within the distance minus the margin, with the face nearest
// to the way toward it.
TEST(VigoPlanner, HeadingFacingASurfaceTurnsTheLeastThatClearsIt) {
  const double a = 0.25, m = 0.05, deg = M_PI / 180.0, right = -0.5 * M_PI;
  // Beyond the half diagonal plus the margin every heading clears the surface.
  for (double h = -180.0; h < 180.0; h += 7.0)
    EXPECT_DOUBLE_EQ(headingFacingSurface(h * deg, 0.0, right, 0.41, a, m), h * deg);
  // A wall 0.33 m to the right of a way along it: 7.4 deg off the way at most.
  EXPECT_NEAR(headingFacingSurface(40.0 * deg, 0.0, right, 0.33, a, m) / deg, 7.4, 0.1);
  EXPECT_NEAR(headingFacingSurface(-60.0 * deg, 0.0, right, 0.33, a, m) / deg, -7.4, 0.1);
  EXPECT_DOUBLE_EQ(headingFacingSurface(5.0 * deg, 0.0, right, 0.33, a, m), 5.0 * deg);
  // Flying at the wall, the face toward it is the front.
  EXPECT_NEAR(headingFacingSurface(-50.0 * deg, -80.0 * deg, right, 0.33, a, m) / deg, -82.6, 0.1);
  // Closer than half the width plus the margin: a face head on.
  EXPECT_NEAR(headingFacingSurface(30.0 * deg, 0.1, 0.2, 0.2, a, m), 0.2, 1e-12);
  // Any case: the extent toward the surface fits, and a heading within the way's face's
  // sector that fits is kept.
  Rng rng(7);
  for (int i = 0; i < 2000; ++i) {
    const double h = rng.uniform(-M_PI, M_PI), w = rng.uniform(-M_PI, M_PI);
    const double b = rng.uniform(-M_PI, M_PI), d = rng.uniform(a + m, 0.5);
    const double out = headingFacingSurface(h, w, b, d, a, m);
    const double rel = std::remainder(b - out, 0.5 * M_PI);
    EXPECT_LE(a * (std::abs(std::cos(rel)) + std::abs(std::sin(rel))), d - m + 1e-9);
    const double face = b + 0.5 * M_PI * std::round(std::remainder(w - b, 2 * M_PI) / (0.5 * M_PI));
    const double off = std::remainder(h - face, 2 * M_PI);
    if (a * (std::cos(off) + std::abs(std::sin(off))) <= d - m && std::abs(off) <= 0.25 * M_PI) {
      EXPECT_DOUBLE_EQ(out, h);
    }
  }
}

// A person crossing the way is in view for the first second only (it leaves the camera's
// field of view as the drone turns away or the bearing grows). With obstacle memory the
// planner keeps avoiding its coasted estimate; without it, it replans through the person.
TEST(VigoPlanner, RemembersAPersonThatLeftTheView) {
  const GridMap map = forestMap({});
  const DynamicObstacle walker = person(1, Vec3(5.0, -3.5, 0.9), Vec3(0.0, 0.9, 0.0));
  VigoPlannerConfig cfg = VigoPlannerConfig::fromConfig(vigoPlusYaml());
  ASSERT_GT(cfg.obstacle_memory_s, 0.0);
  VigoPlanner remembering(cfg);
  const Outcome o = fly(remembering, map, Vec3(0, 0, 1), Vec3(10, 0, 1), {walker}, 30.0, 3.0);
  EXPECT_TRUE(o.reached) << remembering.lastFailure();
  EXPECT_GT(o.min_person_distance, 0.6);
  cfg.obstacle_memory_s = 0.0;
  VigoPlanner forgetting(cfg);
  const Outcome f = fly(forgetting, map, Vec3(0, 0, 1), Vec3(10, 0, 1), {walker}, 30.0, 3.0);
  EXPECT_LT(f.min_person_distance, 0.6);
}

// A planner of `cfg` reset at (0, 0, 1), level and facing +x, with its goal at (goal_x, 0, 1),
// and the input that ticks it (the drone stays at its start).
struct StartedPlanner {
  StartedPlanner(const VigoPlannerConfig& cfg, const GridMap& map, double goal_x) : planner(cfg) {
    in.state.position = Vec3(0, 0, 1);
    in.goal = Vec3(goal_x, 0, 1);
    in.map = &map;
    planner.reset(in.state, in.goal);
  }
  VigoPlanner planner;
  PlannerInput in;
};

// obstacle_memory_min_report_s (ours): a person reported for one planning call only is not
// remembered once its report ends; one reported for 0.4 s is.
TEST(VigoPlanner, RemembersOnlyObstaclesReportedLongEnough) {
  const GridMap map = forestMap({});
  const DynamicObstacle walker = person(1, Vec3(5.0, -3.5, 0.9), Vec3(0.0, 0.9, 0.0));
  const auto remembered = [&](double min_report_s, double reported_s) {
    VigoPlannerConfig cfg = VigoPlannerConfig::fromConfig(vigoPlusYaml());
    cfg.obstacle_memory_min_report_s = min_report_s;
    StartedPlanner started(cfg, map, 10.0);
    VigoPlanner& planner = started.planner;
    PlannerInput& in = started.in;
    for (double t = 0.0; t < reported_s + 0.25; t += 0.1) {
      in.time_s = t;
      in.obstacles.clear();
      if (t <= reported_s + 1e-9) in.obstacles.push_back(walker);
      planner.tick(in);
    }
    return planner.lastPlan().obstacles.size();
  };
  EXPECT_EQ(remembered(0.0, 0.0), 1u);
  EXPECT_EQ(remembered(0.3, 0.0), 0u);
  EXPECT_EQ(remembered(0.3, 0.4), 1u);
}

// Ticks `planner` every 0.01 s from (0, 0, 1) toward (10, 0, 1) along its own setpoints, with
// `walker` (moving at constant velocity) in the obstacle list until visible_until_s; returns
// the planner after until_s.
// `each` (if any) sees every flown state.
// The same with a walker whose state at time t is walkerAt(t) (it may turn).
// The loop of both: `perceive` fills each tick's input (time, state, map and goal are set)
// from the time and the flown state.
void flyFrom0To10(VigoPlanner& planner, const StaticMapView& map,
                  const std::function<void(double, const VehicleState&, PlannerInput&)>& perceive,
                  double until_s, const std::function<void(double, const VehicleState&)>& each) {
  VehicleState state;
  state.position = Vec3(0, 0, 1);
  planner.reset(state, Vec3(10, 0, 1));
  for (int k = 0; k * 0.01 <= until_s; ++k) {
    const double t = 0.01 * k;
    PlannerInput in;
    in.time_s = t;
    in.state = state;
    in.map = &map;
    in.goal = Vec3(10, 0, 1);
    perceive(t, state, in);
    planner.tick(in);
    if (const auto sp = planner.setpoint(t + 0.01)) {
      state.position = sp->position;
      state.velocity = sp->velocity;
      state.attitude = Quat(Eigen::AngleAxisd(sp->yaw, Vec3::UnitZ()));
    }
    if (each) each(t, state);
  }
}

void flyWithMotion(VigoPlanner& planner, const StaticMapView& map,
                   const std::function<DynamicObstacle(double)>& walkerAt, double visible_until_s,
                   double until_s,
                   const std::function<void(double, const VehicleState&)>& each = nullptr) {
  flyFrom0To10(
      planner, map,
      [&](double t, const VehicleState&, PlannerInput& in) {
        if (t < visible_until_s) in.obstacles.push_back(walkerAt(t));
      },
      until_s, each);
}

void flyWithWalker(VigoPlanner& planner, const StaticMapView& map, const DynamicObstacle& walker,
                   double visible_until_s, double until_s,
                   const std::function<void(double, const VehicleState&)>& each = nullptr) {
  const auto at = [&](double t) {
    DynamicObstacle o = walker;
    o.position += o.velocity * t;
    return o;
  };
  flyWithMotion(planner, map, at, visible_until_s, until_s, each);
}

// obstacle_memory_last_seen (ours): a person crossing the way at 1 m/s 3 m ahead leaves the
// view at 0.5 s (last seen at (3, 0.5)), walking away from the way; it may have stopped or
// turned back. With the key the planner also plans against the person standing where it was
// last seen, for as long as the memory holds it (3 s), and the drone passes that place outside
// the plan check's collision circle (0.35 + 0.45 m); without it the coasted estimate has walked
// on, and the drone flies on close by the place.
TEST(VigoPlanner, RemembersWhereAPersonWasLastSeen) {
  const GridMap map = forestMap({});
  const Vec3 last_seen(3.0, 0.49, 0.9);  // at the last tick that saw it (0.49 s)
  const auto fly = [&](bool key, double until_s, double* nearest, double min_report_s = 0.0) {
    VigoPlannerConfig cfg = VigoPlannerConfig::fromConfig(vigoPlusYaml());
    cfg.obstacle_memory_last_seen = key;
    cfg.obstacle_memory_last_seen_min_report_s = min_report_s;
    auto planner = std::make_unique<VigoPlanner>(cfg);
    *nearest = 1e9;
    flyWithWalker(*planner, map, person(1, Vec3(3.0, 0.0, 0.9), Vec3(0.0, 1.0, 0.0)), 0.5, until_s,
                  [&](double, const VehicleState& s) {
                    *nearest = std::min(*nearest, (s.position - last_seen).head<2>().norm());
                  });
    return planner;
  };
  const auto standing = [&](const VigoPlanner& planner) {
    const auto& obstacles = planner.lastPlan().obstacles;
    return std::count_if(obstacles.begin(), obstacles.end(), [&](const DynamicObstacle& o) {
      return o.velocity.norm() < 1e-9 && (o.position - last_seen).head<2>().norm() < 1e-6;
    });
  };
  double near_with = 0.0, near_without = 0.0, unused = 0.0;
  EXPECT_EQ(standing(*fly(true, 1.0, &unused)), 1);
  EXPECT_EQ(standing(*fly(false, 1.0, &unused)), 0);
  EXPECT_EQ(standing(*fly(true, 3.7, &unused)), 0);  // forgotten 3 s after it was last seen
  // Reported for 0.49 s only: no copy when the key asks for a report of 1 s or more.
  EXPECT_EQ(standing(*fly(true, 1.0, &unused, 0.4)), 1);
  EXPECT_EQ(standing(*fly(true, 1.0, &unused, 1.0)), 0);
  fly(true, 4.0, &near_with);
  fly(false, 4.0, &near_without);
  std::printf("nearest to where the person was last seen: %.2f m with the key, %.2f m without\n",
              near_with, near_without);
  EXPECT_GT(near_with, 0.9);
  EXPECT_LT(near_without, 0.8);
  EXPECT_FALSE(VigoPlannerConfig::fromConfig(vigoPlusYaml()).obstacle_memory_last_seen);
}

// hull_face_margin_m (ours): a wall beside the way, its face 0.33 m right of the straight
// line, and a remembered person beyond it draws the look 60 deg to the right. Without the key
// the hull passes the wall yawed, a corner nearer than its centre's clearance allows (it
// touches); with it the heading stays within a few degrees of the way while the wall is near,
// and the hull clears it by at least about the margin.
TEST(VigoPlanner, TurnsAFaceTowardAWallItPassesClose) {
  GridMap map(Vec3(-3, -6, 0), Vec3(22, 12, 3), 0.1, 0.3);
  map.addBox(Box3{Vec3(4.0, -0.83, 1.5), Vec3(4.0, 1.0, 3.0)});  // face at y = -0.33
  const DynamicObstacle walker = person(1, Vec3(2.5, -1.8, 0.9), Vec3(0.3, -0.3, 0.0));
  const auto gap = [&](double margin, double* max_off_deg) {
    VigoPlannerConfig cfg = VigoPlannerConfig::fromConfig(vigoPlusYaml());
    cfg.hull_face_margin_m = margin;
    VigoPlanner planner(cfg);
    double g = 1e9;
    *max_off_deg = 0.0;
    flyWithWalker(planner, map, walker, 0.3, 5.0, [&](double, const VehicleState& s) {
      if (s.position.x() < 2.0 || s.position.x() > 6.0) return;
      const double rel = std::remainder(-0.5 * M_PI - s.yaw(), 0.5 * M_PI);
      const double extent = 0.25 * (std::abs(std::cos(rel)) + std::abs(std::sin(rel)));
      g = std::min(g, s.position.y() + 0.33 - extent);
      *max_off_deg = std::max(*max_off_deg, std::abs(s.yaw()) * 180.0 / M_PI);
    });
    return g;
  };
  double off_without = 0.0, off_with = 0.0;
  const double without = gap(0.0, &off_without), with = gap(0.05, &off_with);
  std::printf(
      "hull gap to the wall %.3f m without the key (yaw up to %.0f deg), %.3f m with it "
      "(%.0f deg)\n",
      without, off_without, with, off_with);
  EXPECT_LT(without, 0.0);
  EXPECT_GT(with, 0.03);
  EXPECT_GT(off_without, 30.0);
  EXPECT_LT(off_with, 15.0);
}

// trail_ghost_s (ours): a person walking across the way ahead also stands, for the planner,
// where it was 0.5 s ago. The plan keeps the ground it just walked clear: the drone passes
// farther from where a person turning back would be, and a standing obstacle gets no copy.
TEST(VigoPlanner, KeepsTheGroundAPersonJustWalkedClear) {
  const GridMap map = forestMap({});
  const DynamicObstacle walker = person(1, Vec3(2.5, -1.0, 0.9), Vec3(0.0, 1.0, 0.0));
  auto fly = [&](double trail_s, double* nearest_trail) {
    VigoPlannerConfig cfg = vigoPlusWithTheCone();
    cfg.trail_ghost_s = trail_s;
    cfg.keep_in_view_deg = 0.0;  // the heading along the way: the copies alone make the difference
    VigoPlanner planner(cfg);
    *nearest_trail = 1e9;
    flyWithWalker(planner, map, walker, 10.0, 4.0, [&](double t, const VehicleState& s) {
      const Vec3 trail = walker.position + (t - 0.5) * walker.velocity;
      *nearest_trail = std::min(*nearest_trail, (s.position - trail).head<2>().norm());
    });
    return planner.lastPlan().obstacles.size();
  };
  double with = 0.0, without = 0.0;
  EXPECT_EQ(fly(0.5, &with), 2u);
  EXPECT_EQ(fly(0.0, &without), 1u);
  EXPECT_GT(with, without + 0.3);  // 2.0 m against 1.4 m
  VigoPlannerConfig cfg = vigoPlusWithTheCone();
  cfg.trail_ghost_s = 0.5;
  StartedPlanner standing(cfg, map, 10.0);
  standing.in.obstacles.push_back(person(2, Vec3(4.0, 1.0, 0.9), Vec3(0.1, 0.0, 0.0)));
  standing.planner.tick(standing.in);
  EXPECT_EQ(standing.planner.lastPlan().obstacles.size(), 1u);
}

// turn_back_copy_range_m (ours): a person walks across the way 3 m ahead, crosses it and
// turns back at once at 2 s, as people do at the ends of their walks, while the drone passes
// behind it. With the turned-back copy the plan keeps clear of where it would walk back, and
// the drone keeps farther from it; a person walking toward the drone gets no copy.
TEST(VigoPlanner, KeepsClearOfAPersonWhoMayTurnBack) {
  const GridMap map = forestMap({});
  const auto walkerAt = [](double t) {
    constexpr double kTurnS = 2.0;
    const double along = t < kTurnS ? t : 2.0 * kTurnS - t;
    return person(1, Vec3(3.0, -0.5 + 1.0 * along, 0.9), Vec3(0.0, t < kTurnS ? 1.0 : -1.0, 0.0));
  };
  auto nearest = [&](double range_m) {
    VigoPlannerConfig cfg = vigoPlusWithTheCone();
    cfg.turn_back_copy_range_m = range_m;
    cfg.keep_in_view_deg = 0.0;  // the heading along the way: the copies alone make the difference
    VigoPlanner planner(cfg);
    double d = 1e9;
    flyWithMotion(planner, map, walkerAt, 10.0, 5.0, [&](double t, const VehicleState& s) {
      d = std::min(d, (s.position - walkerAt(t).position).head<2>().norm());
    });
    return d;
  };
  const double with = nearest(3.0), without = nearest(0.0);
  EXPECT_GT(with, without + 0.5);  // 1.92 m against 0.93 m centre to centre
  VigoPlannerConfig cfg = VigoPlannerConfig::fromConfig(vigoPlusYaml());
  cfg.turn_back_copy_range_m = 3.0;
  StartedPlanner approaching(cfg, map, 10.0);
  approaching.in.obstacles.push_back(person(2, Vec3(2.5, 0.5, 0.9), Vec3(-0.8, 0.0, 0.0)));
  approaching.in.obstacles.push_back(person(3, Vec3(2.5, -0.8, 0.9), Vec3(0.0, -0.8, 0.0)));
  approaching.planner.tick(approaching.in);
  EXPECT_EQ(approaching.planner.lastPlan().obstacles.size(), 3u);  // person 3 recedes
}

// obstacle_memory_growth_mps (ours): a remembered person's footprint grows on every side by
// the rate times the time it has been unseen.
TEST(VigoPlanner, RememberedObstacleGrowsWhileUnseen) {
  const GridMap map = forestMap({});
  const DynamicObstacle walker = person(1, Vec3(4.0, 1.0, 0.9), Vec3(0.0, 0.8, 0.0));
  for (const double growth : {0.0, 0.5}) {
    VigoPlannerConfig cfg = VigoPlannerConfig::fromConfig(vigoPlusYaml());
    cfg.obstacle_memory_growth_mps = growth;
    VigoPlanner planner(cfg);
    flyWithWalker(planner, map, walker, 0.5, 1.5);
    const auto& obstacles = planner.lastPlan().obstacles;
    ASSERT_EQ(obstacles.size(), 1u);
    // Coasted at its last velocity: its position gives the time of the last plan.
    const double plan_s = (obstacles[0].position.y() - 1.0) / 0.8;
    EXPECT_GT(plan_s, 1.2);
    const double unseen_s = plan_s - 0.49;  // last seen at 0.49 s
    EXPECT_NEAR(obstacles[0].size.x(), walker.size.x() + 2.0 * growth * unseen_s, 1e-6);
    EXPECT_NEAR(obstacles[0].size.y(), walker.size.y() + 2.0 * growth * unseen_s, 1e-6);
  }
}

// obstacle_memory_turns_at_walls (ours): a remembered person walking at a wall turns back
// where its leading side meets it, and before the turn the planner also gets its mirror copy
// beyond the wall, walking back toward it. The wall's face is at y = 3, the person (0.5 m wide)
// starts at y = 1 walking +y at 1 m/s, so its centre turns at y = 2.75 after 1.75 m (to the
// map's 0.1 m).
TEST(VigoPlanner, RememberedPersonTurnsBackAtAWall) {
  GridMap map = forestMap({});
  map.addBox(Box3{Vec3(8.0, 3.15, 1.5), Vec3(20.0, 0.3, 3.0)});
  const DynamicObstacle seen = person(1, Vec3(5.0, 1.0, 0.9), Vec3(0.0, 1.0, 0.0));
  // Before the turn: coasted, and the mirror copy steps out of the wall as it steps in.
  DynamicObstacle before = seen;
  const std::optional<DynamicObstacle> mirror = coastTurningAtWalls(map, 1.0, 2.0, before);
  EXPECT_NEAR(before.position.y(), 2.0, 1e-9);
  EXPECT_NEAR(before.velocity.y(), 1.0, 1e-9);
  ASSERT_TRUE(mirror.has_value());
  EXPECT_NEAR(mirror->position.y(), 3.5, 0.21);  // 2.75 + (2.75 - 2.0)
  EXPECT_NEAR(mirror->velocity.y(), -1.0, 1e-9);
  EXPECT_NEAR(mirror->position.x(), 5.0, 1e-9);
  // The two meet at the turn: after the 0.75 s to it, the mirror is where the person is.
  EXPECT_NEAR(mirror->position.y() + 0.75 * mirror->velocity.y(),
              before.position.y() + 0.75 * before.velocity.y(), 0.41);
  // After the turn: walking back, no copy.
  DynamicObstacle after = seen;
  EXPECT_FALSE(coastTurningAtWalls(map, 2.5, 0.5, after).has_value());
  EXPECT_NEAR(after.position.y(), 2.0, 0.21);  // 2.75 - (2.5 - 1.75)
  EXPECT_NEAR(after.velocity.y(), -1.0, 1e-9);
  // No wall within reach, or too slow to reach it: coasts through.
  DynamicObstacle far = seen;
  EXPECT_FALSE(coastTurningAtWalls(map, 0.5, 0.5, far).has_value());
  EXPECT_NEAR(far.position.y(), 1.5, 1e-9);
  DynamicObstacle slow = person(2, Vec3(5.0, 2.0, 0.9), Vec3(0.0, 0.2, 0.0));
  EXPECT_FALSE(coastTurningAtWalls(map, 5.0, 0.0, slow).has_value());
  EXPECT_NEAR(slow.position.y(), 3.0, 1e-9);

  // In the planner: seen until 0.5 s, planned against at 2.6 s, the turn is there with the key
  // and not without it.
  const auto plannedY = [&](bool turns) {
    VigoPlannerConfig cfg = VigoPlannerConfig::fromConfig(vigoPlusYaml());
    cfg.obstacle_memory_turns_at_walls = turns;
    StartedPlanner started(cfg, map, 10.0);
    for (double t = 0.0; t < 2.65; t += 0.1) {
      started.in.time_s = t;
      started.in.obstacles.clear();
      if (t < 0.55) {
        DynamicObstacle o = seen;
        o.position += t * o.velocity;
        started.in.obstacles.push_back(o);
      }
      started.planner.tick(started.in);
    }
    const auto& obstacles = started.planner.lastPlan().obstacles;
    EXPECT_EQ(obstacles.size(), 1u);
    return obstacles.empty() ? 0.0 : obstacles[0].position.y() * obstacles[0].velocity.y();
  };
  EXPECT_LT(plannedY(true), 0.0);   // walking back (-y) at y > 0
  EXPECT_GT(plannedY(false), 3.0);  // through the wall
  EXPECT_FALSE(VigoPlannerConfig::fromConfig(vigoYaml()).obstacle_memory_turns_at_walls);
}

// look_offset_deg (ours): a person seen walking away to the left of the way leaves the view;
// while the memory holds it within look_range_m, the heading turns toward it (at most the
// offset from the travel direction). Without it the heading stays along the way.
TEST(VigoPlanner, LooksTowardARememberedPersonThatLeftTheView) {
  const GridMap map = forestMap({});
  const DynamicObstacle walker = person(1, Vec3(2.5, 1.2, 0.9), Vec3(0.0, 0.8, 0.0));
  auto yawAfter = [&](double offset_deg) {
    VigoPlannerConfig cfg = VigoPlannerConfig::fromConfig(vigoPlusYaml());
    cfg.look_offset_deg = offset_deg;
    VigoPlanner planner(cfg);
    flyWithWalker(planner, map, walker, 0.5, 1.5);
    return planner.setpoint(1.5)->yaw * 180.0 / M_PI;
  };
  const double looking = yawAfter(60.0), not_looking = yawAfter(0.0);
  EXPECT_GT(looking, 25.0);
  EXPECT_LE(looking, 60.0 + 1e-6);
  EXPECT_LT(std::abs(not_looking), 10.0);
}

// keep_in_view_deg (ours): a person seen all the time walks away to the left of the way; its
// bearing grows past 25 deg and the heading turns to keep it there (at most
// keep_in_view_max_deg from the travel direction), where without the key it follows the way
// and the person slides out of the +-39.6 deg view. A standing person draws no turn, and the
// keep does not need the look (look_offset_deg 0).
TEST(VigoPlanner, KeepsAPersonSeenCloseByInView) {
  const GridMap map = forestMap({});
  const auto yawAfter = [&](const DynamicObstacle& walker, double keep_deg) {
    VigoPlannerConfig cfg = VigoPlannerConfig::fromConfig(vigoPlusYaml());
    cfg.keep_in_view_deg = keep_deg;
    cfg.look_offset_deg = 0.0;
    VigoPlanner planner(cfg);
    flyWithWalker(planner, map, walker, 10.0, 1.5);
    return planner.setpoint(1.5)->yaw * 180.0 / M_PI;
  };
  const DynamicObstacle walker = person(1, Vec3(2.5, 1.2, 0.9), Vec3(0.0, 0.8, 0.0));
  const double keeping = yawAfter(walker, 25.0), not_keeping = yawAfter(walker, 0.0);
  EXPECT_GT(keeping, 15.0);
  EXPECT_LE(keeping, VigoPlannerConfig::fromConfig(vigoPlusYaml()).keep_in_view_max_deg + 1e-6);
  EXPECT_LT(std::abs(not_keeping), 10.0);
  const DynamicObstacle standing = person(2, Vec3(2.5, 1.2, 0.9), Vec3(0.0, 0.0, 0.0));
  EXPECT_LT(std::abs(yawAfter(standing, 25.0)), 10.0);
}

// unseen_plan_looks_ahead (ours): the keep in view turns the heading toward a person walking
// beside the way; where the plan's first second crosses space the map has never observed (here
// everything beyond x = 0.5 m), the key keeps the heading on the travel direction instead. Where
// the map has observed the way, the keep turns as before.
TEST(VigoPlanner, FacesAPlanThroughUnseenSpace) {
  const GridMap grid = forestMap({});
  const PartlyUnseen unseen(grid, [](const Vec3& p) { return p.x() > 0.5; });
  const auto yawAfter = [&](const StaticMapView& map, bool key) {
    VigoPlannerConfig cfg = VigoPlannerConfig::fromConfig(vigoPlusYaml());
    cfg.look_offset_deg = 0.0;
    cfg.unseen_plan_looks_ahead = key;
    VigoPlanner planner(cfg);
    flyWithWalker(planner, map, person(1, Vec3(2.5, 1.2, 0.9), Vec3(0.0, 0.8, 0.0)), 10.0, 1.5);
    return planner.setpoint(1.5)->yaw * 180.0 / M_PI;
  };
  EXPECT_GT(yawAfter(unseen, false), 15.0);
  EXPECT_LT(std::abs(yawAfter(unseen, true)), 10.0);
  EXPECT_GT(yawAfter(grid, true), 15.0);
}

// threat_look_deg (ours): flying along a wall 1 m to its right with nobody in sight, the
// heading turns toward the open left, where an unseen person could come from, and comes back
// toward the way as that side is seen; without the key, or without the cameras' views in the
// input, it follows the travel direction.
TEST(VigoPlanner, LooksWhereAnUnseenPersonCouldComeFrom) {
  GridMap map = forestMap({});
  map.addBox(Box3{Vec3(8.0, -1.0, 1.25), Vec3(22.0, 0.2, 2.5)});
  const auto headings = [&](double key_deg, bool views) {
    VigoPlannerConfig cfg = VigoPlannerConfig::fromConfig(vigoPlusYaml());
    cfg.threat_look_deg = key_deg;
    VigoPlanner planner(cfg);
    double sum = 0.0, most = 0.0;
    int n = 0;
    flyFrom0To10(
        planner, map,
        [&](double, const VehicleState&, PlannerInput& in) {
          if (!views) return;
          in.view_yaws_rad = {0.0};
          in.view_half_angle_rad = 39.64 * M_PI / 180.0;
        },
        4.0,
        [&](double t, const VehicleState& s) {
          if (t < 0.5) return;
          const double yaw = s.yaw() * 180.0 / M_PI;
          sum += yaw;
          most = std::max(most, yaw);
          ++n;
        });
    return std::pair<double, double>(sum / n, most);
  };
  const auto [mean_on, most_on] = headings(30.0, true);
  const auto [mean_off, most_off] = headings(0.0, true);
  const auto [mean_blind, most_blind] = headings(30.0, false);
  std::printf("heading 0.5-4 s: mean %.1f deg, most %.1f deg (off: %.1f, %.1f; no views: %.1f)\n",
              mean_on, most_on, mean_off, most_off, mean_blind);
  EXPECT_GT(most_on, 20.0);
  EXPECT_LE(most_on, 30.0 + 1.0);
  EXPECT_GT(mean_on, 5.0);
  EXPECT_LT(std::abs(mean_off), 2.0);
  EXPECT_LT(std::abs(most_off), 3.0);
  EXPECT_DOUBLE_EQ(mean_blind, mean_off);
  EXPECT_DOUBLE_EQ(VigoPlannerConfig::fromConfig(vigoPlusYaml()).threat_look_deg, 0.0);
}

// look_covers_most (ours): one person walks along on the left of the way, the nearest, and
// two walk along on the right, a little farther. The keep turns the heading left toward the
// nearest (the two on the right leave the view); weighing all three, the heading turns right,
// where two of them are covered.
TEST(VigoPlanner, TheHeadingCoversTheMostPeople) {
  const GridMap map = forestMap({});
  const std::vector<DynamicObstacle> people = {
      person(1, Vec3(1.3, 1.5, 0.9), Vec3(1.0, 0.0, 0.0)),
      person(2, Vec3(1.8, -1.8, 0.9), Vec3(1.0, 0.0, 0.0)),
      person(3, Vec3(1.2, -1.9, 0.9), Vec3(1.0, 0.0, 0.0))};
  const auto yawAt1s = [&](bool covers) {
    VigoPlannerConfig cfg = VigoPlannerConfig::fromConfig(vigoPlusYaml());
    cfg.look_covers_most = covers;
    VigoPlanner planner(cfg);
    flyFrom0To10(
        planner, map,
        [&](double t, const VehicleState&, PlannerInput& in) {
          for (DynamicObstacle o : people) {
            o.position += o.velocity * t;
            in.obstacles.push_back(o);
          }
        },
        1.0, nullptr);
    return planner.setpoint(1.0)->yaw * 180.0 / M_PI;
  };
  const double nearest = yawAt1s(false), most = yawAt1s(true);
  std::printf("heading at 1 s: keep the nearest %.1f deg, cover the most %.1f deg\n", nearest,
              most);
  EXPECT_GT(nearest, 10.0);
  EXPECT_LT(most, -10.0);
  EXPECT_FALSE(VigoPlannerConfig::fromConfig(vigoPlusYaml()).look_covers_most);
}

// keep_side_cut_in_view (ours): a track the view cuts at its side, which perception does not
// report, turns the heading toward it when it closes on the drone (a person crossing toward
// the way), not when it slides along with the drone (the visible part of a wall at the image's
// side); it is never avoided (the plans see no obstacle).
TEST(VigoPlanner, TurnsTowardAClosingTrackCutByTheViewsSide) {
  const GridMap map = forestMap({});
  const auto fly = [&](bool key, bool with_drone, std::size_t* planned_obstacles) {
    VigoPlannerConfig cfg = VigoPlannerConfig::fromConfig(vigoPlusYaml());
    cfg.look_offset_deg = 0.0;
    cfg.keep_side_cut_in_view = key;
    VigoPlanner planner(cfg);
    double max_yaw = 0.0;
    *planned_obstacles = 0;
    flyFrom0To10(
        planner, map,
        [&](double t, const VehicleState& state, PlannerInput& in) {
          // Crossing: from 3 m ahead and 3.5 m to the left toward the way at 1 m/s. Sliding:
          // 2 m ahead and 1.8 m to the left of the drone, at the drone's own velocity.
          in.side_cut_movers.push_back(
              with_drone ? person(7, state.position + Vec3(2.0, 1.8, -0.1), state.velocity)
                         : person(7, Vec3(3.0, 3.5 - 1.0 * t, 0.9), Vec3(0.0, -1.0, 0.0)));
        },
        1.5,
        [&](double t, const VehicleState& state) {
          *planned_obstacles = std::max(*planned_obstacles, planner.lastPlan().obstacles.size());
          if (t > 0.5) max_yaw = std::max(max_yaw, state.yaw() * 180.0 / M_PI);
        });
    return max_yaw;
  };
  std::size_t obstacles = 0;
  const double crossing = fly(true, false, &obstacles);
  EXPECT_EQ(obstacles, 0u);
  const double crossing_off = fly(false, false, &obstacles), sliding = fly(true, true, &obstacles);
  EXPECT_GT(crossing, 15.0);
  EXPECT_LT(crossing_off, 5.0);
  EXPECT_LT(sliding, 5.0);
}

// avoid_side_cut_movers (ours): a side-cut mover walking toward the drone is planned against
// as a moving obstacle of at least a person's footprint; one sliding along with the drone (the
// visible part of a wall at the image's side) is not, nor any without the key.
TEST(VigoPlanner, AvoidsASideCutMoverThatClosesOnIt) {
  const GridMap map = forestMap({});
  const auto planned = [&](bool key, const DynamicObstacle& mover) {
    VigoPlannerConfig cfg = VigoPlannerConfig::fromConfig(vigoPlusYaml());
    cfg.avoid_side_cut_movers = key;
    StartedPlanner started(cfg, map, 10.0);
    started.in.state.velocity = Vec3(1.0, 0.0, 0.0);
    started.in.side_cut_movers.push_back(mover);
    started.planner.tick(started.in);
    return started.planner.lastPlan().obstacles;
  };
  DynamicObstacle crossing = person(3, Vec3(3.0, 3.0, 0.9), Vec3(0.0, -1.0, 0.0));
  crossing.size.head<2>() = Vec2(0.1, 0.1);  // the sliver the view leaves of it
  const auto with = planned(true, crossing);
  ASSERT_EQ(with.size(), 1u);
  EXPECT_EQ(with[0].id, 3);
  EXPECT_GE(with[0].size.x(), 0.5);
  EXPECT_GE(with[0].size.y(), 0.5);
  EXPECT_TRUE(planned(false, crossing).empty());
  DynamicObstacle sliding = crossing;
  sliding.velocity = Vec3(1.0, 0.0, 0.0);
  EXPECT_TRUE(planned(true, sliding).empty());
}

// side_cut_yield_speed_mps (ours): while a side-cut mover closes on the drone within
// look_range_m, the plan cruises at no more than the yield speed; a sliding one (the visible part
// of a wall at the image's side), one beyond the range, or any without the key leaves the
// cruise speed alone.
TEST(VigoPlanner, YieldsToASideCutMoverThatClosesOnIt) {
  const GridMap map = forestMap({});
  const auto speedAt1s = [&](double yield, const DynamicObstacle& mover) {
    VigoPlannerConfig cfg = VigoPlannerConfig::fromConfig(vigoPlusYaml());
    cfg.side_cut_yield_speed_mps = yield;
    StartedPlanner started(cfg, map, 10.0);
    started.in.state.velocity = Vec3(1.0, 0.0, 0.0);
    started.in.side_cut_movers.push_back(mover);
    started.planner.tick(started.in);
    return started.planner.setpoint(1.0)->velocity.norm();
  };
  DynamicObstacle crossing = person(3, Vec3(3.0, 2.0, 0.9), Vec3(0.0, -1.0, 0.0));
  crossing.size.head<2>() = Vec2(0.1, 0.1);
  EXPECT_LT(speedAt1s(0.5, crossing), 0.65);
  EXPECT_GT(speedAt1s(0.0, crossing), 1.2);
  DynamicObstacle sliding = crossing;
  sliding.velocity = Vec3(1.0, 0.0, 0.0);
  EXPECT_GT(speedAt1s(0.5, sliding), 1.2);
  DynamicObstacle far = crossing;
  far.position = Vec3(6.0, 3.0, 0.9);  // 6.7 m: beyond the 4 m look range
  EXPECT_GT(speedAt1s(0.5, far), 1.2);
}

// look_only_approaching (ours): the look turns toward a remembered person walking toward the
// drone, not toward one walking away (the heading then stays along the way).
TEST(VigoPlanner, LooksOnlyTowardARememberedPersonThatApproaches) {
  const GridMap map = forestMap({});
  auto yawAfter = [&](const DynamicObstacle& walker, bool only_approaching) {
    VigoPlannerConfig cfg = VigoPlannerConfig::fromConfig(vigoPlusYaml());
    cfg.look_offset_deg = 60.0;
    cfg.look_only_approaching = only_approaching;
    VigoPlanner planner(cfg);
    flyWithWalker(planner, map, walker, 0.5, 1.5);
    return planner.setpoint(1.5)->yaw * 180.0 / M_PI;
  };
  const DynamicObstacle away = person(1, Vec3(2.5, 1.2, 0.9), Vec3(0.0, 0.8, 0.0));
  const DynamicObstacle toward = person(1, Vec3(3.0, 2.6, 0.9), Vec3(0.0, -0.5, 0.0));
  EXPECT_GT(yawAfter(away, false), 25.0);
  EXPECT_LT(std::abs(yawAfter(away, true)), 10.0);
  EXPECT_GT(yawAfter(toward, true), 25.0);
}

// scan_amplitude_deg (ours): in free space the heading sweeps to both sides of the travel
// direction (+x) by about the amplitude, within the yaw-rate limit; off, it stays on +x.
TEST(VigoPlanner, ScanningSweepsTheHeadingToBothSides) {
  const GridMap map = forestMap({});
  auto yawRange = [&](double amplitude_deg) {
    VigoPlannerConfig cfg = VigoPlannerConfig::fromConfig(vigoPlusYaml());
    cfg.scan_amplitude_deg = amplitude_deg;
    cfg.scan_period_s = 2.0;
    VigoPlanner planner(cfg);
    VehicleState state;
    state.position = Vec3(0, 0, 1);
    planner.reset(state, Vec3(20, 0, 1));
    double lo = 0.0, hi = 0.0, last = 0.0, max_step = 0.0;
    for (int k = 0; k <= 600; ++k) {
      const double t = 0.01 * k;
      PlannerInput in;
      in.time_s = t;
      in.state = state;
      in.map = &map;
      in.goal = Vec3(20, 0, 1);
      planner.tick(in);
      const auto sp = planner.setpoint(t + 0.01);
      if (!sp) continue;
      state.position = sp->position;
      state.velocity = sp->velocity;
      if (t > 2.0) {  // at cruise speed
        lo = std::min(lo, sp->yaw);
        hi = std::max(hi, sp->yaw);
      }
      if (k > 0) max_step = std::max(max_step, std::abs(std::remainder(sp->yaw - last, 2 * M_PI)));
      last = sp->yaw;
    }
    EXPECT_LE(max_step, cfg.yaw_rate_max_radps * 0.01 + 1e-9);
    return std::make_pair(lo * 180.0 / M_PI, hi * 180.0 / M_PI);
  };
  const auto [lo, hi] = yawRange(25.0);
  EXPECT_LT(lo, -20.0);
  EXPECT_GT(hi, 20.0);
  EXPECT_GT(lo, -25.0 - 1.0);
  EXPECT_LT(hi, 25.0 + 1.0);
  const auto [off_lo, off_hi] = yawRange(0.0);
  EXPECT_GT(off_lo, -2.0);
  EXPECT_LT(off_hi, 2.0);
}

// predictedClearance: time-aligned with the linear prediction, to the footprint's half
// diagonal, over the given horizon only; the vehicle rests at the trajectory's end.
TEST(VigoPlanner, PredictedClearanceIsTimeAligned) {
  ControlPoints still(3, BsplineTrajectory::kMinPoints + 3);
  for (Eigen::Index i = 0; i < still.cols(); ++i) still.col(i) = Vec3(0, 0, 1);
  const BsplineTrajectory hover(still, 0.1);
  // Passes 1 m beside the hovering vehicle 1 s from now.
  const DynamicObstacle passer = person(1, Vec3(-2.0, 1.0, 0.9), Vec3(2.0, 0.0, 0.0));
  const double half_diagonal = 0.5 * std::sqrt(0.5);
  EXPECT_NEAR(predictedClearance(hover, {passer}, 2.0), 1.0 - half_diagonal, 1e-9);
  EXPECT_NEAR(predictedClearance(hover, {passer}, 0.5), std::sqrt(2.0) - half_diagonal, 1e-9);
  EXPECT_TRUE(std::isinf(predictedClearance(hover, {}, 2.0)));
}

// candidate_clearance_m (ours): a person crossing the way at 1.5 m/s, so that the one plan of
// the call passes it with less predicted clearance than the threshold; the call then flies
// the alternative (slower, or a detour to one side) with the most clearance. Off, or with the
// person far away, the call's plan is the plain one.
TEST(VigoPlanner, SeveralCandidatesWhenThePlanPassesAPersonClosely) {
  const GridMap map = forestMap({});
  const auto clearanceOfPlan = [&](double threshold, const DynamicObstacle& walker) {
    VigoPlannerConfig cfg = VigoPlannerConfig::fromConfig(vigoPlusYaml());
    cfg.candidate_clearance_m = threshold;
    VigoPlanner planner(cfg);
    VehicleState s;
    s.position = Vec3(0, 0, 1);
    s.velocity = Vec3(1.0, 0, 0);
    planner.reset(s, Vec3(10, 0, 1));
    PlannerInput in;
    in.state = s;
    in.map = &map;
    in.goal = Vec3(10, 0, 1);
    in.obstacles = {walker};
    planner.tick(in);
    EXPECT_TRUE(planner.lastPlan().success);
    return planner.trajectory() ? predictedClearance(*planner.trajectory(), in.obstacles,
                                                     cfg.optimizer.field.prediction_horizon_s)
                                : -1.0;
  };
  const DynamicObstacle crossing = person(1, Vec3(3.0, 2.5, 0.9), Vec3(0.0, -1.5, 0.0));
  const double one = clearanceOfPlan(0.0, crossing);
  const double chosen = clearanceOfPlan(1.0, crossing);
  std::printf("predicted clearance: one plan %.2f m, with candidates %.2f m\n", one, chosen);
  EXPECT_LT(one, 1.0);
  EXPECT_GT(chosen, one + 0.1);
  const DynamicObstacle far = person(1, Vec3(3.0, 9.0, 0.9), Vec3(0.0, -1.0, 0.0));
  EXPECT_DOUBLE_EQ(clearanceOfPlan(0.0, far), clearanceOfPlan(1.0, far));
}

// yaw_lead_s (ours): around a pillar in the way the heading follows where the drone will be a
// second later, so it turns into each bend before the drone does; on a straight way it is the
// travel direction, as without the key.
TEST(VigoPlanner, LooksIntoTheTurnWithAYawLead) {
  const auto plan = [](double lead, const GridMap& map) {
    VigoPlannerConfig cfg = VigoPlannerConfig::fromConfig(vigoPlusYaml());
    cfg.yaw_lead_s = lead;
    auto planner = std::make_unique<VigoPlanner>(cfg);
    VehicleState s;
    s.position = Vec3(0, 0, 1);
    planner->reset(s, Vec3(8, 0, 1));
    PlannerInput in;
    in.state = s;
    in.map = &map;
    in.goal = Vec3(8, 0, 1);
    planner->tick(in);
    return planner;
  };
  const GridMap bend = forestMap({Pillar{Vec2(3.0, 0.0), 0.5}});
  const auto plain = plan(0.0, bend), leading = plan(1.0, bend);
  ASSERT_TRUE(plain->trajectory() && leading->trajectory());
  const BsplineTrajectory& traj = *leading->trajectory();
  int nearer = 0, farther = 0;
  for (double t = 0.5; t + 1.0 < traj.duration(); t += 0.05) {
    const Vec3 chord = traj.position(t + 1.0) - traj.position(t);
    const Vec3 v = traj.velocity(t);
    const double ahead = std::atan2(chord.y(), chord.x()), now = std::atan2(v.y(), v.x());
    if (std::abs(std::remainder(ahead - now, 2 * M_PI)) < 0.15) continue;  // no bend here
    const auto off = [&](const VigoPlanner& p) {
      return std::abs(std::remainder(p.setpoint(t)->yaw - ahead, 2 * M_PI));
    };
    if (off(*leading) + 0.01 < off(*plain)) ++nearer;
    if (off(*leading) > off(*plain) + 0.01) ++farther;
  }
  EXPECT_GT(nearer, 10);
  EXPECT_EQ(farther, 0);
  // A straight way: the same heading with and without the lead.
  const GridMap open = forestMap({});
  const auto a = plan(0.0, open), b = plan(1.0, open);
  for (double t = 0.5; t + 1.0 < b->trajectory()->duration(); t += 0.25)
    EXPECT_NEAR(a->setpoint(t)->yaw, b->setpoint(t)->yaw, 1e-6);
}

// start_hold_s (ours): the drone hovers at its start for the warm-up, then flies its plan;
// without the key it leaves from the first tick.
TEST(VigoPlanner, HoversAtTheStartForTheWarmUp) {
  const GridMap open = forestMap({});
  const auto distance_after = [&](double hold, double t_end) {
    VigoPlannerConfig cfg = VigoPlannerConfig::fromConfig(vigoPlusYaml());
    cfg.start_hold_s = hold;
    StartedPlanner started(cfg, open, 8.0);
    VigoPlanner& planner = started.planner;
    PlannerInput& in = started.in;
    double farthest = 0.0;
    for (double t = 0.0; t <= t_end + 1e-9; t += 0.1) {
      in.time_s = t;
      planner.tick(in);
      const auto sp = planner.setpoint(t);
      EXPECT_TRUE(sp.has_value());
      if (sp) farthest = std::max(farthest, (sp->position - in.state.position).norm());
    }
    EXPECT_EQ(planner.stats().failures, 0);
    return farthest;
  };
  EXPECT_LT(distance_after(0.7, 0.6), 1e-6);  // still where it started
  EXPECT_GT(distance_after(0.0, 0.6), 0.1);   // already on its way
  EXPECT_GT(distance_after(0.7, 1.5), 0.1);   // on its way after the warm-up
}

TEST(VigoPlannerConfig, ShippedConfigParses) {
  const VigoPlannerConfig c = VigoPlannerConfig::fromConfig(vigoYaml());
  EXPECT_DOUBLE_EQ(c.v_max_mps, 1.5);
  EXPECT_DOUBLE_EQ(c.a_max_mps2, 2.0);
  EXPECT_DOUBLE_EQ(c.replan_period_s, 0.1);
  EXPECT_DOUBLE_EQ(c.max_path_length_m, 7.0);
  EXPECT_DOUBLE_EQ(c.optimizer.inflate_factor, 1.5);
  EXPECT_EQ(c.optimizer.lbfgs_memory, 16);
  EXPECT_TRUE(c.optimizer.dynamic_enabled);
  EXPECT_TRUE(c.optimizer.field.use_prediction);
  // The paper's method: every option of ours is off.
  EXPECT_EQ(c.escape_directions, 0);
  EXPECT_EQ(c.obstacle_memory_s, 0.0);
  EXPECT_FALSE(c.fallback_astar);
  EXPECT_TRUE(c.yaw_to_goal);
  EXPECT_EQ(c.optimizer.static_penalty, GuidePenaltyShape::kCubic);
  EXPECT_EQ(c.optimizer.dynamic_check, DynamicCheckMode::kCurrent);
  EXPECT_EQ(c.optimizer.time_refine_iterations, 0);
  EXPECT_DOUBLE_EQ(c.optimizer.control_limit_ratio, 1.0);
  EXPECT_FALSE(c.optimizer.field.vertical_band);
  EXPECT_EQ(c.optimizer.field.radius, ObstacleRadius::kMinHalfWidth);
  // The struct's defaults are the same method (one statement of each value, in vigo.yaml).
  const VigoPlannerConfig d;
  EXPECT_EQ(d.escape_directions, c.escape_directions);
  EXPECT_EQ(d.fallback_astar, c.fallback_astar);
  EXPECT_EQ(d.yaw_to_goal, c.yaw_to_goal);
  EXPECT_EQ(d.cruise_speed_mps, c.cruise_speed_mps);
  EXPECT_EQ(d.optimizer.static_safe_distance_m, c.optimizer.static_safe_distance_m);
  EXPECT_EQ(d.optimizer.lbfgs_max_iterations, c.optimizer.lbfgs_max_iterations);
  EXPECT_EQ(d.optimizer.field.safety_distance_m, c.optimizer.field.safety_distance_m);
  // vigo_plus switches them on.
  const VigoPlannerConfig p = VigoPlannerConfig::fromConfig(vigoPlusYaml());
  EXPECT_GT(p.escape_directions, 0);
  EXPECT_GT(p.obstacle_memory_s, 0.0);
  EXPECT_TRUE(p.fallback_astar);
  EXPECT_EQ(p.optimizer.dynamic_check, DynamicCheckMode::kPredicted);
}

// Every value of the struct's defaults is the one configs/vigo.yaml states (the YAML file is
// the statement of the method; the defaults only repeat it, so they must agree).
TEST(VigoPlannerConfig, StructDefaultsAreVigoYaml) {
  const VigoPlannerConfig y = VigoPlannerConfig::fromConfig(vigoYaml());
  const VigoPlannerConfig d;
#define VIGO_EXPECT_DEFAULT(field) EXPECT_EQ(d.field, y.field) << #field
  VIGO_EXPECT_DEFAULT(v_max_mps);
  VIGO_EXPECT_DEFAULT(a_max_mps2);
  VIGO_EXPECT_DEFAULT(replan_period_s);
  VIGO_EXPECT_DEFAULT(max_path_length_m);
  VIGO_EXPECT_DEFAULT(flight_height_m);
  VIGO_EXPECT_DEFAULT(cruise_speed_mps);
  VIGO_EXPECT_DEFAULT(profile_acceleration_mps2);
  VIGO_EXPECT_DEFAULT(knot_interval_s);
  VIGO_EXPECT_DEFAULT(min_path_samples);
  VIGO_EXPECT_DEFAULT(min_plan_distance_m);
  VIGO_EXPECT_DEFAULT(max_tracking_error_m);
  VIGO_EXPECT_DEFAULT(yaw_rate_max_radps);
  VIGO_EXPECT_DEFAULT(yaw_step_s);
  VIGO_EXPECT_DEFAULT(yaw_min_speed_mps);
  VIGO_EXPECT_DEFAULT(trajectory_sample_step_s);
  VIGO_EXPECT_DEFAULT(escape_directions);
  VIGO_EXPECT_DEFAULT(escape_distance_m);
  VIGO_EXPECT_DEFAULT(escape_attempts);
  VIGO_EXPECT_DEFAULT(escape_max_bearing_deg);
  VIGO_EXPECT_DEFAULT(obstacle_memory_s);
  VIGO_EXPECT_DEFAULT(obstacle_memory_growth_mps);
  VIGO_EXPECT_DEFAULT(yaw_to_goal);
  VIGO_EXPECT_DEFAULT(look_offset_deg);
  VIGO_EXPECT_DEFAULT(look_range_m);
  VIGO_EXPECT_DEFAULT(scan_amplitude_deg);
  VIGO_EXPECT_DEFAULT(scan_period_s);
  VIGO_EXPECT_DEFAULT(fallback_astar);
  VIGO_EXPECT_DEFAULT(fallback_clearance_m);
  VIGO_EXPECT_DEFAULT(optimizer.v_max_mps);
  VIGO_EXPECT_DEFAULT(optimizer.a_max_mps2);
  VIGO_EXPECT_DEFAULT(optimizer.weight_control);
  VIGO_EXPECT_DEFAULT(optimizer.weight_smooth);
  VIGO_EXPECT_DEFAULT(optimizer.weight_static);
  VIGO_EXPECT_DEFAULT(optimizer.weight_dynamic);
  VIGO_EXPECT_DEFAULT(optimizer.inflate_factor);
  VIGO_EXPECT_DEFAULT(optimizer.max_reguide_iterations);
  VIGO_EXPECT_DEFAULT(optimizer.lbfgs_memory);
  VIGO_EXPECT_DEFAULT(optimizer.lbfgs_max_iterations);
  VIGO_EXPECT_DEFAULT(optimizer.lbfgs_epsilon);
  VIGO_EXPECT_DEFAULT(optimizer.lbfgs_past);
  VIGO_EXPECT_DEFAULT(optimizer.lbfgs_delta);
  VIGO_EXPECT_DEFAULT(optimizer.lbfgs_max_linesearch);
  VIGO_EXPECT_DEFAULT(optimizer.static_safe_distance_m);
  VIGO_EXPECT_DEFAULT(optimizer.static_penalty);
  VIGO_EXPECT_DEFAULT(optimizer.plan_in_z);
  VIGO_EXPECT_DEFAULT(optimizer.dynamic_enabled);
  VIGO_EXPECT_DEFAULT(optimizer.dynamic_check);
  VIGO_EXPECT_DEFAULT(optimizer.dynamic_check_horizon_s);
  VIGO_EXPECT_DEFAULT(optimizer.dynamic_collision_margin_m);
  VIGO_EXPECT_DEFAULT(optimizer.dynamic_check_step_s);
  VIGO_EXPECT_DEFAULT(optimizer.static_check_step_fraction);
  VIGO_EXPECT_DEFAULT(optimizer.control_limit);
  VIGO_EXPECT_DEFAULT(optimizer.control_limit_ratio);
  VIGO_EXPECT_DEFAULT(optimizer.time_scaling);
  VIGO_EXPECT_DEFAULT(optimizer.feasibility_check_step_s);
  VIGO_EXPECT_DEFAULT(optimizer.anchor_scaled_start);
  VIGO_EXPECT_DEFAULT(optimizer.time_refine_iterations);
  VIGO_EXPECT_DEFAULT(optimizer.time_refine_tolerance);
  VIGO_EXPECT_DEFAULT(optimizer.field.prediction_horizon_s);
  VIGO_EXPECT_DEFAULT(optimizer.field.safety_distance_m);
  VIGO_EXPECT_DEFAULT(optimizer.field.radius);
  VIGO_EXPECT_DEFAULT(optimizer.field.use_prediction);
  VIGO_EXPECT_DEFAULT(optimizer.field.vertical_band);
  VIGO_EXPECT_DEFAULT(optimizer.field.vertical_margin_m);
  VIGO_EXPECT_DEFAULT(optimizer.guide.planar);
  VIGO_EXPECT_DEFAULT(optimizer.guide.astar.max_nodes);
  VIGO_EXPECT_DEFAULT(optimizer.guide.astar.max_iterations);
  VIGO_EXPECT_DEFAULT(optimizer.guide.astar.search_margin_m);
  VIGO_EXPECT_DEFAULT(optimizer.guide.astar.planar);
  VIGO_EXPECT_DEFAULT(optimizer.guide.astar.min_height_m);
  VIGO_EXPECT_DEFAULT(optimizer.guide.astar.max_height_m);
#undef VIGO_EXPECT_DEFAULT
}

TEST(VigoPlannerConfig, AblationSwitches) {
  const ConfigNode no_rh = parseConfigText(
      "type: vigo\ndynamic_cost:\n  use_prediction: false\n  check: current\n", "no_rh.yaml");
  const VigoPlannerConfig a = VigoPlannerConfig::fromConfig(no_rh);
  EXPECT_FALSE(a.optimizer.field.use_prediction);
  EXPECT_EQ(a.optimizer.dynamic_check, DynamicCheckMode::kCurrent);
  const ConfigNode no_vision =
      parseConfigText("type: vigo\ndynamic_cost:\n  enabled: false\n", "nv.yaml");
  EXPECT_FALSE(VigoPlannerConfig::fromConfig(no_vision).optimizer.dynamic_enabled);
}

TEST(VigoPlannerConfig, UnknownKeysAndBadValuesThrow) {
  EXPECT_THROW(VigoPlannerConfig::fromConfig(parseConfigText("type: vigo\nbogus: 1\n", "a.yaml")),
               ConfigError);
  EXPECT_THROW(
      VigoPlannerConfig::fromConfig(parseConfigText("optimizer:\n  weight_smoth: 1.0\n", "b.yaml")),
      ConfigError);
  EXPECT_THROW(
      VigoPlannerConfig::fromConfig(parseConfigText("guide_points:\n  max_nodez: 5\n", "c.yaml")),
      ConfigError);
  EXPECT_THROW(VigoPlannerConfig::fromConfig(
                   parseConfigText("dynamic_cost:\n  check: sometimes\n", "d.yaml")),
               ConfigError);
  EXPECT_THROW(VigoPlannerConfig::fromConfig(parseConfigText("limits:\n  v_max: -1\n", "e.yaml")),
               ConfigError);
  EXPECT_THROW(VigoPlannerConfig::fromConfig(
                   parseConfigText("navigation:\n  fallback_path: rrt\n", "g.yaml")),
               ConfigError);
  EXPECT_FALSE(VigoPlannerConfig::fromConfig(
                   parseConfigText("navigation:\n  fallback_path: none\n", "h.yaml"))
                   .fallback_astar);
  EXPECT_THROW(VigoPlannerConfig::fromConfig(
                   parseConfigText("navigation:\n  stuck_escape_s: -1\n", "i.yaml")),
               ConfigError);
  EXPECT_EQ(VigoPlannerConfig::fromConfig(
                parseConfigText("navigation:\n  stuck_escape_s: 1.5\n", "j.yaml"))
                .stuck_escape_s,
            1.5);
  EXPECT_THROW(VigoPlannerConfig::fromConfig(
                   parseConfigText("navigation:\n  escape_retreat_m: -0.5\n", "k.yaml")),
               ConfigError);
  EXPECT_THROW(VigoPlannerConfig::fromConfig(
                   parseConfigText("navigation:\n  side_cut_yield_speed_mps: -1\n", "m.yaml")),
               ConfigError);
  EXPECT_TRUE(VigoPlannerConfig::fromConfig(
                  parseConfigText("navigation:\n  unseen_plan_looks_ahead: true\n", "n.yaml"))
                  .unseen_plan_looks_ahead);
  EXPECT_THROW(VigoPlannerConfig::fromConfig(
                   parseConfigText("navigation:\n  unseen_plan_looks_ahead: 3\n", "o.yaml")),
               ConfigError);
  EXPECT_THROW(VigoPlannerConfig::fromConfig(
                   parseConfigText("dynamic_cost:\n  field_shape: blob\n", "p.yaml")),
               ConfigError);
  const VigoPlannerConfig frustum = VigoPlannerConfig::fromConfig(parseConfigText(
      "dynamic_cost:\n  field_shape: frustum\n  collision_margin_m: 0.4\n", "q.yaml"));
  EXPECT_DOUBLE_EQ(frustum.optimizer.field.end_margin_m, 0.4);  // the check's collision circle
  EXPECT_EQ(frustum.optimizer.field.shape, FieldShape::kFrustum);
  EXPECT_TRUE(VigoPlannerConfig::fromConfig(
                  parseConfigText("dynamic_cost:\n  field_shape: tube\n", "r.yaml"))
                  .optimizer.field.shape == FieldShape::kTube);
  EXPECT_EQ(VigoPlannerConfig::fromConfig(
                parseConfigText("navigation:\n  escape_retreat_m: 3\n", "l.yaml"))
                .escape_retreat_m,
            3.0);
  EXPECT_THROW(VigoPlannerConfig::fromConfig(
                   parseConfigText("navigation:\n  unseen_escape_looks_ahead: 2\n", "m.yaml")),
               ConfigError);
  try {
    VigoPlannerConfig::fromConfig(
        parseConfigText("navigation:\n  replan_period_s: 0.1\n  typo: 2\n", "f.yaml"));
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "navigation.typo");
    EXPECT_EQ(e.line(), 3);
  }
}

}  // namespace
}  // namespace vigo
