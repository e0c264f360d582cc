// Scenario parsing: the shipped suites load; every kind of bad input gets its error.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "sim/scenario.h"

namespace vigo {

namespace {
const std::string kRoot = VIGO_SOURCE_DIR;

// Writes `text` as an environment file, and a suite that names it, into a fresh directory.
std::string writeSuite(const std::string& test, const std::string& env_text,
                       const std::string& suite_extra = "") {
  namespace fs = std::filesystem;
  const fs::path dir =
      fs::temp_directory_path() / ("vigo_scn_" + test + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "env.yaml") << env_text;
  std::ofstream(dir / "suite.yaml") << "name: t\nseed: 1\nruns: 1\nenvironments: [env.yaml]\n"
                                    << suite_extra;
  return (dir / "suite.yaml").string();
}

const char* kGoodEnv =
    "name: e\n"
    "bounds: {min: [-1, -5, 0], max: [10, 5, 3]}\n"
    "start: [0, 0]\n"
    "goals: [[5, 0]]\n"
    "static:\n"
    "  - {type: cylinder, center: [2.5, 2.0], radius: 0.3}\n"
    "moving:\n"
    "  - {pattern: crossing, from: [3, -3], to: [3, 3], speed: [0.5, 1.0]}\n";

// Expects loadSuite to throw a ConfigError whose message contains all the fragments.
void expectError(const std::string& suite, const std::vector<std::string>& fragments,
                 int line = -1) {
  try {
    loadSuite(suite);
    FAIL() << "no error for " << suite;
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    for (const auto& f : fragments) {
      EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
    }
    if (line >= 0) {
      EXPECT_EQ(e.line(), line) << msg;
    }
  }
}
}  // namespace

TEST(Scenario, ShippedPaperSuiteLoads) {
  const SuiteSpec s = loadSuite(kRoot + "/scenarios/paper.yaml");
  EXPECT_EQ(s.runs, 20);
  ASSERT_EQ(s.environments.size(), 3u);
  for (const auto& e : s.environments) EXPECT_EQ(e.numTrajectories(), 7) << e.name;
  EXPECT_EQ(s.methods, (std::vector<std::string>{"ego", "vigo_no_vision", "vigo_no_rh", "vigo",
                                                 "vigo_plus", "vigo_fake"}));
  // People walk as in the authors' simulator: 0.5 m/s, turning in place at 0.8 rad/s.
  for (const auto& e : s.environments)
    for (const auto& m : e.moving) {
      EXPECT_EQ(m.speed_min, 0.5) << e.name << " " << m.name;
      EXPECT_EQ(m.speed_max, 0.5) << e.name << " " << m.name;
      EXPECT_EQ(m.turn_rate_rad_s, 0.8) << e.name << " " << m.name;
    }
  const auto& forest = s.environment("forest");
  int trees = 0;
  for (const auto& sh : forest.shapes) trees += sh.name.rfind("tree_", 0) == 0;
  EXPECT_GT(trees, 20);
}

TEST(Scenario, ForestIsDeterministicAndKeepsItsSpacing) {
  const SuiteSpec a = loadSuite(kRoot + "/scenarios/paper.yaml");
  const SuiteSpec b = loadSuite(kRoot + "/scenarios/paper.yaml");
  const auto& fa = a.environment("forest").shapes;
  const auto& fb = b.environment("forest").shapes;
  ASSERT_EQ(fa.size(), fb.size());
  for (std::size_t i = 0; i < fa.size(); ++i) EXPECT_EQ(fa[i].center, fb[i].center);
  const auto& spec = a.environment("forest").forest;
  for (std::size_t i = 0; i < fa.size(); ++i)
    for (std::size_t j = i + 1; j < fa.size(); ++j) {
      const double gap =
          Vec2(fa[i].center.x() - fa[j].center.x(), fa[i].center.y() - fa[j].center.y()).norm() -
          fa[i].radius() - fa[j].radius();
      EXPECT_GE(gap, spec.min_spacing_m - 1e-9);
    }
}

TEST(Scenario, MovingObstaclesAreSeededPerRun) {
  const SuiteSpec s = loadSuite(kRoot + "/scenarios/paper.yaml");
  const auto& env = s.environment("corridor");
  const auto a =
      instantiateMovingObstacles(env, runSeed(s.seed, env.name, 0), env.goals[0], 1.5, 40);
  const auto b =
      instantiateMovingObstacles(env, runSeed(s.seed, env.name, 0), env.goals[0], 1.5, 40);
  const auto c =
      instantiateMovingObstacles(env, runSeed(s.seed, env.name, 1), env.goals[0], 1.5, 40);
  ASSERT_EQ(a.size(), 9u);
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].trajectory.position(3.7), b[i].trajectory.position(3.7));
    differs = differs || a[i].trajectory.position(3.7) != c[i].trajectory.position(3.7);
    EXPECT_GE(a[i].trajectory.speed(), 0.5);
    EXPECT_LE(a[i].trajectory.speed(), 1.5);
  }
  EXPECT_TRUE(differs);
}

// No person starts within the episode's start clearance of the drone, in any trajectory of
// the shipped paper and crowd suites' first 200 runs. Before the wanderers' waypoints were
// redrawn, paper.yaml forest goal 4 run 13 started person_3 in contact with the drone (the
// 32 phases along its first waypoints all started too close), a collision at 0.002 s for
// every method.
TEST(Scenario, NoPersonStartsOnTheDrone) {
  for (const std::string suite : {"paper", "crowd"}) {
    const SuiteSpec s = loadSuite(kRoot + "/scenarios/" + suite + ".yaml");
    for (const auto& env : s.environments)
      for (int run = 0; run < 200; ++run)
        for (int goal = 1; goal <= env.numTrajectories(); ++goal) {
          const Vec3 start = env.goals[static_cast<std::size_t>(goal - 1)];
          const auto movers = instantiateMovingObstacles(env, runSeed(s.seed, env.name, run), start,
                                                         s.episode.start_clearance_m, 40);
          for (const auto& m : movers) {
            const Vec3 p = m.trajectory.position(0.0);
            const double gap = (p - start).head<2>().norm() - 0.5 * m.size.head<2>().norm();
            EXPECT_GE(gap, s.episode.start_clearance_m - 1e-9)
                << suite << " " << env.name << " run " << run << " goal " << goal << " " << m.name;
          }
        }
  }
}

TEST(Scenario, ShippedCrowdSuiteKeepsTheEnvironmentsSpeeds) {
  const SuiteSpec s = loadSuite(kRoot + "/scenarios/crowd.yaml");
  EXPECT_EQ(s.runs, 20);
  EXPECT_EQ(s.seed, 2023u);
  EXPECT_TRUE(s.moving.empty());
  ASSERT_EQ(s.environments.size(), 3u);
  for (const auto& e : s.environments)
    for (const auto& m : e.moving) {
      EXPECT_EQ(m.speed_min, 0.5) << e.name << " " << m.name;
      EXPECT_EQ(m.speed_max, 1.5) << e.name << " " << m.name;
      EXPECT_EQ(m.turn_rate_rad_s, 0.0) << e.name << " " << m.name;
    }
}

// The authors' Gazebo worlds as translated: their walls and boxes, their persons as
// 0.5 x 0.5 x 1.8 m boxes walking back and forth at 0.5 m/s with 0.8 rad/s turns in place and
// whole-second legs.
TEST(Scenario, AuthorsWorldsLoad) {
  const SuiteSpec s = loadSuite(kRoot + "/scenarios/authors.yaml");
  EXPECT_EQ(s.runs, 20);
  ASSERT_EQ(s.environments.size(), 3u);
  const struct {
    const char* name;
    std::size_t shapes, persons;
    Vec2 lo, hi;  // outer faces of the static boxes (the authors' README)
  } expected[] = {{"corridor_dynamic_9", 13, 9, {-0.575, -2.575}, {40.575, 2.575}},
                  {"floorplan1_dynamic_6", 22, 6, {-20.075, -10.075}, {20.075, 10.075}},
                  {"floorplan2_dynamic_5", 13, 5, {-10.075, -10.075}, {10.075, 10.075}}};
  for (const auto& x : expected) {
    const EnvironmentSpec& e = s.environment(x.name);
    EXPECT_EQ(e.numTrajectories(), 7) << x.name;
    EXPECT_EQ(e.shapes.size(), x.shapes) << x.name;
    ASSERT_EQ(e.moving.size(), x.persons) << x.name;
    Vec2 lo(1e9, 1e9), hi(-1e9, -1e9);
    for (const StaticShape& sh : e.shapes) {
      ASSERT_EQ(sh.kind, StaticShape::Kind::Box) << sh.name;
      EXPECT_GE(sh.size.z(), 2.0) << sh.name;  // no floor slab
      EXPECT_NEAR(sh.center.z(), 0.5 * sh.size.z(), 1e-9) << sh.name;
      const double c = std::abs(std::cos(sh.yaw)), sn = std::abs(std::sin(sh.yaw));
      const Vec2 half(0.5 * (c * sh.size.x() + sn * sh.size.y()),
                      0.5 * (sn * sh.size.x() + c * sh.size.y()));
      lo = lo.cwiseMin(sh.center.head<2>() - half);
      hi = hi.cwiseMax(sh.center.head<2>() + half);
    }
    EXPECT_NEAR((lo - x.lo).norm(), 0.0, 1e-3) << x.name;
    EXPECT_NEAR((hi - x.hi).norm(), 0.0, 1e-3) << x.name;
    for (const MovingObstacleSpec& m : e.moving) {
      EXPECT_EQ(m.pattern, MovingObstacleSpec::Pattern::Patrol) << m.name;
      EXPECT_FALSE(m.loop) << m.name;
      EXPECT_EQ(m.speed_min, 0.5) << m.name;
      EXPECT_EQ(m.speed_max, 0.5) << m.name;
      EXPECT_EQ(m.turn_rate_rad_s, 0.8) << m.name;
      EXPECT_EQ(m.leg_timing, LegTiming::WholeSeconds) << m.name;
      EXPECT_EQ(m.size, Vec3(0.5, 0.5, 1.8)) << m.name;
    }
  }
  // Placement by the saved <state>: corridor boxes where the README puts them, including the two
  // without a state entry, and floorplan1's diagonal wall.
  const auto shape = [&](const std::string& env, const std::string& name) {
    for (const auto& sh : s.environment(env).shapes)
      if (sh.name == name) return sh;
    ADD_FAILURE() << "no shape " << name;
    return StaticShape{};
  };
  EXPECT_NEAR(
      (shape("corridor_dynamic_9", "box_1_1_2_3").center.head<2>() - Vec2(3.322, -1.210)).norm(), 0,
      1e-3);
  EXPECT_NEAR(
      (shape("corridor_dynamic_9", "box_1_1_2_0").center.head<2>() - Vec2(22.582, 1.860)).norm(), 0,
      1e-3);
  EXPECT_NEAR(
      (shape("corridor_dynamic_9", "box_1_8_1_2_1").center.head<2>() - Vec2(36.087, 0.922)).norm(),
      0, 1e-3);
  EXPECT_EQ(shape("corridor_dynamic_9", "box_1_8_1_2_1").size, Vec3(1.8, 1, 2));
  EXPECT_NEAR(shape("floorplan1_dynamic_6", "floorplan1_Wall_22").yaw, -0.51239, 1e-9);
  EXPECT_NEAR(shape("floorplan2_dynamic_5", "floorplan2_Wall_12").center.x(), 5.00504, 1e-9);
  // Start and goals: 0.8 m from every wall and 0.75 m from every person's path.
  for (const auto& e : s.environments)
    for (const Vec3& g : e.goals) {
      EXPECT_GE(staticClearance(e, g), 0.8) << e.name << " " << g.transpose();
      EXPECT_EQ(g.z(), 1.0);
    }
}

namespace {
// The zero-phase trajectory of a person of a loaded environment (the run's phase aside, what
// instantiateMovingObstacles builds).
ObstacleTrajectory unphased(const MovingObstacleSpec& m) {
  return makePatrol(m.waypoints, m.speed_min, 0.0, m.size.z(), m.turn_rate_rad_s, m.leg_timing);
}
}  // namespace

TEST(Scenario, AuthorsPeopleWalkAsTheirPlugin) {
  const SuiteSpec s = loadSuite(kRoot + "/scenarios/authors.yaml");
  const double reverse = M_PI / 0.8;  // a turn around in place at 0.8 rad/s: 3.93 s
  // floorplan1 person3: (-14, -3) -> (-8, -3) -> (-1.5, -6): a 6 m leg of 12 s, a corner of
  // atan(3 / 6.5) rad, a 7.16 m leg timed 14 s (0.511 m/s), a reversal, and back.
  const MovingObstacleSpec& p3 = s.environment("floorplan1_dynamic_6").moving[2];
  ASSERT_EQ(p3.name, "person3");
  const ObstacleTrajectory t = unphased(p3);
  const double corner = std::atan2(3.0, 6.5) / 0.8, leg2 = std::hypot(6.5, 3.0);
  EXPECT_DOUBLE_EQ(t.legDuration(0), 12.0);
  EXPECT_DOUBLE_EQ(t.legDuration(1), 14.0);
  EXPECT_NEAR(t.period(), 2 * (12.0 + 14.0) + 2 * corner + 2 * reverse, 1e-9);
  EXPECT_NEAR((t.position(6.0) - Vec3(-11, -3, 0.9)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((t.velocity(6.0) - Vec3(0.5, 0, 0)).norm(), 0.0, 1e-12);
  for (const double dt : {0.01, 0.5 * corner, corner - 0.01}) {  // turning at (-8, -3)
    EXPECT_NEAR((t.position(12.0 + dt) - Vec3(-8, -3, 0.9)).norm(), 0.0, 1e-9) << dt;
    EXPECT_EQ(t.velocity(12.0 + dt), Vec3::Zero()) << dt;
  }
  const double mid = 12.0 + corner + 7.0;
  EXPECT_NEAR((t.position(mid) - Vec3(-4.75, -4.5, 0.9)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(t.velocity(mid).norm(), leg2 / 14.0, 1e-12);
  const double far = 12.0 + corner + 14.0;  // at (-1.5, -6), turning around
  for (const double dt : {0.01, 0.5 * reverse, reverse - 0.01}) {
    EXPECT_NEAR((t.position(far + dt) - Vec3(-1.5, -6, 0.9)).norm(), 0.0, 1e-9) << dt;
    EXPECT_EQ(t.velocity(far + dt), Vec3::Zero()) << dt;
  }
  EXPECT_NEAR((t.velocity(far + reverse + 1.0) + Vec3(6.5, -3, 0) / 14.0).norm(), 0.0, 1e-12);
  // corridor person4: a 1.5 m leg, 3 s each way, 3.93 s standing at each end.
  const MovingObstacleSpec& p4 = s.environment("corridor_dynamic_9").moving[3];
  ASSERT_EQ(p4.name, "person4");
  EXPECT_NEAR(unphased(p4).period(), 6.0 + 2 * reverse, 1e-9);
  // The run's trajectories: phases differ, the walk does not. Every person of every world is
  // either standing or walking at 0.5 m/s (or its whole-second leg's speed, never slower).
  for (const auto& e : s.environments) {
    const auto a = instantiateMovingObstacles(e, runSeed(s.seed, e.name, 0), e.goals[0], 1.5, 40);
    const auto b = instantiateMovingObstacles(e, runSeed(s.seed, e.name, 1), e.goals[0], 1.5, 40);
    bool differs = false;
    for (std::size_t i = 0; i < a.size(); ++i) {
      EXPECT_NEAR(a[i].trajectory.period(), unphased(e.moving[i]).period(), 1e-9)
          << e.name << " " << i;
      differs = differs || a[i].trajectory.position(0.0) != b[i].trajectory.position(0.0);
      for (double tt = 0.05; tt < a[i].trajectory.period(); tt += 0.25) {
        const double v = a[i].trajectory.velocity(tt).norm();
        EXPECT_TRUE(v == 0.0 || (v >= 0.5 - 1e-12 && v < 0.52))
            << e.name << " " << i << " " << tt << " " << v;
      }
    }
    EXPECT_TRUE(differs) << e.name;
  }
}

TEST(Scenario, GoodFileLoads) {
  const SuiteSpec s = loadSuite(writeSuite("good", kGoodEnv));
  EXPECT_EQ(s.environments[0].goals.size(), 2u);
  EXPECT_DOUBLE_EQ(s.environments[0].goals[1].z(), 1.0);
}

TEST(Scenario, MalformedYaml) {
  expectError(writeSuite("malformed", "name: e\nbounds: {min: [0, 0, 0], max: [1, 1\n"),
              {"env.yaml", "malformed YAML"});
}

TEST(Scenario, UnknownKey) {
  std::string env = kGoodEnv;
  env += "colour: red\n";
  expectError(writeSuite("unknown_key", env), {"env.yaml:9", "colour", "unknown key"}, 9);
}

TEST(Scenario, WrongType) {
  std::string env = kGoodEnv;
  env.replace(env.find("radius: 0.3"), 11, "radius: big");
  expectError(writeSuite("wrong_type", env), {"env.yaml:6", "radius", "expected a number"}, 6);
}

TEST(Scenario, NegativeSpeed) {
  std::string env = kGoodEnv;
  env.replace(env.find("speed: [0.5, 1.0]"), 17, "speed: -1.0");
  expectError(writeSuite("negative_speed", env), {"env.yaml:8", "speed", "> 0"}, 8);
}

TEST(Scenario, TurnRate) {
  // Absent: 0 (instant turns); given: read for every pattern and passed to the trajectory.
  const SuiteSpec defaults = loadSuite(writeSuite("turn_default", kGoodEnv));
  EXPECT_DOUBLE_EQ(defaults.environments[0].moving[0].turn_rate_rad_s, 0.0);
  std::string env = kGoodEnv;
  env.replace(env.find("speed: [0.5, 1.0]"), 17, "speed: 1.0, turn_rate_rad_s: 0.5");
  env +=
      "  - {pattern: patrol, waypoints: [[6, -3], [6, 3]], turn_rate_rad_s: 0}\n"
      "  - {pattern: wander, region: {min: [7, -3], max: [9, 3]}, turn_rate_rad_s: 1.2}\n";
  const SuiteSpec suite = loadSuite(writeSuite("turn_rate", env));
  const EnvironmentSpec& e = suite.environments[0];
  ASSERT_EQ(e.moving.size(), 3u);
  EXPECT_DOUBLE_EQ(e.moving[0].turn_rate_rad_s, 0.5);
  EXPECT_DOUBLE_EQ(e.moving[1].turn_rate_rad_s, 0.0);
  EXPECT_DOUBLE_EQ(e.moving[2].turn_rate_rad_s, 1.2);
  const auto movers = instantiateMovingObstacles(e, 7, e.goals[0], 1.5, 40);
  EXPECT_DOUBLE_EQ(movers[0].trajectory.turnRate(), 0.5);
  // 6 m there and back at 1 m/s, and a reversal of pi / 0.5 s at each end.
  EXPECT_NEAR(movers[0].trajectory.period(), 12.0 + 2 * M_PI / 0.5, 1e-12);
  EXPECT_DOUBLE_EQ(movers[2].trajectory.turnRate(), 1.2);
}

// The overrides of track-eval --obstacle-speed / --turn-rate: every person of the environment.
TEST(Scenario, ObstacleSpeedAndTurnRateOverrides) {
  std::string env = kGoodEnv;
  env += "  - {pattern: wander, region: {min: [7, -3], max: [9, 3]}, turn_rate_rad_s: 1.2}\n";
  SuiteSpec suite = loadSuite(writeSuite("overrides", env));
  EnvironmentSpec& e = suite.environments[0];
  ASSERT_GE(e.moving.size(), 2u);
  setObstacleSpeed(e, 0.5);
  setObstacleTurnRate(e, 0.8);
  for (const MovingObstacleSpec& m : e.moving) {
    EXPECT_EQ(m.speed_min, 0.5);
    EXPECT_EQ(m.speed_max, 0.5);
    EXPECT_EQ(m.turn_rate_rad_s, 0.8);
  }
  for (const MovingObstacle& o : instantiateMovingObstacles(e, 7, e.goals[0], 1.5, 40)) {
    EXPECT_DOUBLE_EQ(o.trajectory.speed(), 0.5);
    EXPECT_DOUBLE_EQ(o.trajectory.turnRate(), 0.8);
  }
}

TEST(Scenario, BadTurnRate) {
  std::string env = kGoodEnv;
  env.replace(env.find("speed: [0.5, 1.0]"), 17, "turn_rate_rad_s: -0.8");
  expectError(writeSuite("negative_turn", env), {"env.yaml:8", "turn_rate_rad_s", ">= 0"}, 8);
  env = kGoodEnv;
  env.replace(env.find("speed: [0.5, 1.0]"), 17, "turn_rate_rad_s: fast");
  expectError(writeSuite("text_turn", env), {"env.yaml:8", "turn_rate_rad_s", "expected a number"},
              8);
}

// `loop` (patrol only) and `leg_timing` (every pattern): absent, today's motion; given, passed on.
TEST(Scenario, LoopAndLegTiming) {
  const SuiteSpec defaults = loadSuite(writeSuite("loop_default", kGoodEnv));
  EXPECT_FALSE(defaults.environments[0].moving[0].loop);
  EXPECT_EQ(defaults.environments[0].moving[0].leg_timing, LegTiming::Exact);
  std::string env = kGoodEnv;
  env.replace(env.find("speed: [0.5, 1.0]"), 17, "speed: 0.5, leg_timing: whole_seconds");
  env +=
      "  - {pattern: patrol, waypoints: [[5, -3], [7, -3], [7, -2]], loop: true, speed: 0.5}\n"
      "  - {pattern: patrol, waypoints: [[5, 3], [7, 3], [7, 2]], loop: false, leg_timing: exact, "
      "speed: 0.5}\n"
      "  - {pattern: wander, region: {min: [7, -3], max: [9, 3]}, leg_timing: whole_seconds}\n";
  const SuiteSpec suite = loadSuite(writeSuite("loop_timing", env));
  const EnvironmentSpec& e = suite.environments[0];
  ASSERT_EQ(e.moving.size(), 4u);
  EXPECT_EQ(e.moving[0].leg_timing, LegTiming::WholeSeconds);
  EXPECT_TRUE(e.moving[1].loop);
  EXPECT_FALSE(e.moving[2].loop);
  EXPECT_EQ(e.moving[3].leg_timing, LegTiming::WholeSeconds);
  const auto movers = instantiateMovingObstacles(e, 7, e.goals[0], 1.5, 40);
  // The crossing's 6 m legs take 12 s either way; the loop closes (2 + 1 + 2.24 m), the patrol
  // goes back (2 + 1 + 1 + 2 m).
  EXPECT_NEAR(movers[0].trajectory.period(), 24.0, 1e-12);
  EXPECT_EQ(movers[1].trajectory.points().size(), 4u);
  EXPECT_EQ(movers[1].trajectory.points().back(), Vec2(5, -3));
  EXPECT_NEAR(movers[1].trajectory.period(), (3.0 + std::sqrt(5.0)) / 0.5, 1e-12);
  EXPECT_EQ(movers[2].trajectory.points().size(), 5u);
  EXPECT_NEAR(movers[2].trajectory.period(), 12.0, 1e-12);
  for (std::size_t i = 0; i + 1 < movers[3].trajectory.points().size(); ++i) {
    const double d = movers[3].trajectory.legDuration(i);
    EXPECT_EQ(d, std::floor(d)) << i;
  }
}

TEST(Scenario, BadLoopAndLegTiming) {
  const std::string patrol = "  - {pattern: patrol, waypoints: [[5, -3], [7, -3]], ";
  std::string env = kGoodEnv;
  env += patrol + "loop: sometimes}\n";
  expectError(writeSuite("bad_loop", env),
              {"env.yaml:9", "moving[1].loop", "true or false", "sometimes"}, 9);
  env = kGoodEnv;
  env += patrol + "leg_timing: rounded}\n";
  expectError(writeSuite("bad_timing", env),
              {"env.yaml:9", "moving[1].leg_timing", "'exact' or 'whole_seconds'", "rounded"}, 9);
  env = kGoodEnv;
  env.replace(env.find("speed: [0.5, 1.0]"), 17, "loop: true");  // a crossing has no loop
  expectError(writeSuite("crossing_loop", env), {"env.yaml:8", "moving[0].loop", "unknown key"}, 8);
}

TEST(Scenario, BadBoxes) {
  std::string env = kGoodEnv;
  env.insert(env.find("moving:"), "  - {type: box, center: [4, 2, 1], yaw: 0.5}\n");
  expectError(writeSuite("box_no_size", env), {"env.yaml:7", "static[1].size", "missing"}, 7);
  env = kGoodEnv;
  env.insert(env.find("moving:"),
             "  - {type: box, center: [4, 2, 1], size: [1, 1, 2], yaw: 0.5, pitch: 0.1}\n");
  expectError(writeSuite("box_pitch", env), {"env.yaml:7", "static[1].pitch", "unknown key"}, 7);
  env = kGoodEnv;
  env.insert(env.find("moving:"),
             "  - {type: box, center: [4, 2, 1], size: [1, 1, 2], yaw: quarter}\n");
  expectError(writeSuite("box_yaw", env), {"env.yaml:7", "static[1].yaw", "expected a number"}, 7);
}

// The suite's `moving:` block applies to every moving obstacle of every environment.
TEST(Scenario, SuiteMovingOverride) {
  std::string env = kGoodEnv;
  env += "  - {pattern: wander, region: {min: [7, -3], max: [9, 3]}, turn_rate_rad_s: 1.2}\n";
  const std::string suite_file = writeSuite("moving_override", env);
  const std::filesystem::path dir = std::filesystem::path(suite_file).parent_path();
  std::ofstream(dir / "env2.yaml")
      << "name: e2\nbounds: {min: [-1, -5, 0], max: [10, 5, 3]}\nstart: [0, 0]\ngoals: [[5, 0]]\n"
         "moving:\n  - {pattern: patrol, waypoints: [[2, -3], [4, -3], [4, 3]], loop: true, speed: "
         "[1.0, 1.5]}\n";
  const std::string two_envs = "name: t\nseed: 1\nruns: 1\nenvironments: [env.yaml, env2.yaml]\n";
  std::ofstream(suite_file)
      << two_envs << "moving:\n  speed: 0.5\n  turn_rate_rad_s: 0.8\n  leg_timing: whole_seconds\n";
  const SuiteSpec s = loadSuite(suite_file);
  ASSERT_EQ(s.environments.size(), 2u);
  ASSERT_TRUE(s.moving.speed_min && s.moving.turn_rate_rad_s && s.moving.leg_timing);
  int count = 0;
  for (const EnvironmentSpec& e : s.environments) {
    for (const MovingObstacleSpec& m : e.moving) {
      EXPECT_EQ(m.speed_min, 0.5) << m.name;
      EXPECT_EQ(m.speed_max, 0.5) << m.name;
      EXPECT_EQ(m.turn_rate_rad_s, 0.8) << m.name;
      EXPECT_EQ(m.leg_timing, LegTiming::WholeSeconds) << m.name;
      ++count;
    }
    for (const MovingObstacle& o : instantiateMovingObstacles(e, 7, e.goals[0], 1.5, 40)) {
      EXPECT_DOUBLE_EQ(o.trajectory.speed(), 0.5);
      EXPECT_DOUBLE_EQ(o.trajectory.turnRate(), 0.8);
    }
  }
  EXPECT_EQ(count, 3);
  EXPECT_TRUE(s.environments[1].moving[0].loop);  // what the override does not name stays
  // A range, and an override of the speed alone.
  std::ofstream(suite_file) << two_envs << "moving: {speed: [0.6, 0.9]}\n";
  const SuiteSpec r = loadSuite(suite_file);
  EXPECT_FALSE(r.moving.turn_rate_rad_s);
  EXPECT_EQ(r.environments[0].moving[1].turn_rate_rad_s, 1.2);
  for (const EnvironmentSpec& e : r.environments)
    for (const MovingObstacle& o : instantiateMovingObstacles(e, 7, e.goals[0], 1.5, 40)) {
      EXPECT_GE(o.trajectory.speed(), 0.6);
      EXPECT_LE(o.trajectory.speed(), 0.9);
    }
  // No block: the environments' own values.
  const SuiteSpec none = loadSuite(writeSuite("moving_none", env));
  EXPECT_TRUE(none.moving.empty());
  EXPECT_EQ(none.environments[0].moving[0].speed_max, 1.0);
}

TEST(Scenario, BadSuiteMovingOverride) {
  expectError(writeSuite("override_key", kGoodEnv, "moving:\n  speed: 0.5\n  pace: fast\n"),
              {"suite.yaml:7", "moving.pace", "unknown key"}, 7);
  expectError(writeSuite("override_speed", kGoodEnv, "moving:\n  speed: -0.5\n"),
              {"suite.yaml:6", "moving.speed", "> 0"}, 6);
  expectError(writeSuite("override_range", kGoodEnv, "moving:\n  speed: [1.5, 0.5]\n"),
              {"suite.yaml:6", "moving.speed", "min <= max"}, 6);
  expectError(writeSuite("override_turn", kGoodEnv, "moving:\n  turn_rate_rad_s: fast\n"),
              {"suite.yaml:6", "moving.turn_rate_rad_s", "expected a number"}, 6);
  expectError(writeSuite("override_timing", kGoodEnv, "moving:\n  leg_timing: rounded\n"),
              {"suite.yaml:6", "moving.leg_timing", "whole_seconds"}, 6);
  expectError(writeSuite("override_scalar", kGoodEnv, "moving: 0.5\n"),
              {"suite.yaml:5", "moving", "mapping"}, 5);
  expectError(writeSuite("override_empty", kGoodEnv, "moving: {}\n"),
              {"suite.yaml:5", "moving", "at least one"}, 5);
}

TEST(Scenario, GoalInsideObstacle) {
  std::string env = kGoodEnv;
  env.replace(env.find("goals: [[5, 0]]"), 15, "goals: [[2.5, 2.0]]");
  expectError(writeSuite("goal_inside", env), {"env.yaml:4", "goal 1", "inside", "cylinder_0"}, 4);
}

TEST(Scenario, GoalOutsideWorld) {
  std::string env = kGoodEnv;
  env.replace(env.find("goals: [[5, 0]]"), 15, "goals: [[50, 0]]");
  expectError(writeSuite("goal_outside", env), {"env.yaml:4", "goal 1", "outside the world"}, 4);
}

TEST(Scenario, MissingFile) {
  expectError(kRoot + "/no/such/suite.yaml", {"suite.yaml", "cannot open"});
  const std::string suite = writeSuite("missing_env", kGoodEnv);
  std::filesystem::remove(std::filesystem::path(suite).parent_path() / "env.yaml");
  expectError(suite, {"suite.yaml:4", "env.yaml", "does not exist"}, 4);
}

TEST(Scenario, BadSuiteSettings) {
  expectError(writeSuite("bad_noise", kGoodEnv, "camera: {noise: heavy}\n"),
              {"camera.noise", "d435i"});
  expectError(writeSuite("bad_limit", kGoodEnv, "episode: {time_limit: -3}\n"),
              {"episode.time_limit", "positive"});
  expectError(writeSuite("bad_suite_key", kGoodEnv, "speed: 3\n"),
              {"suite.yaml:5", "speed", "unknown key"}, 5);
}

TEST(Scenario, ShapeDistances) {
  StaticShape box;
  box.kind = StaticShape::Kind::Box;
  box.center = Vec3(0, 0, 1);
  box.size = Vec3(2, 1, 2);
  box.yaw = M_PI / 2;  // now 1 m along x, 2 m along y
  EXPECT_NEAR(box.distance(Vec3(1.5, 0, 1)), 1.0, 1e-9);
  EXPECT_NEAR(box.distance(Vec3(0, 2, 1)), 1.0, 1e-9);
  EXPECT_NEAR(box.distance(Vec3(0, 0, 1)), -0.5, 1e-9);
  StaticShape cyl;
  cyl.kind = StaticShape::Kind::Cylinder;
  cyl.center = Vec3(0, 0, 1);
  cyl.size = Vec3(1, 1, 2);
  EXPECT_NEAR(cyl.distance(Vec3(3, 0, 1)), 2.5, 1e-9);
  EXPECT_NEAR(cyl.distance(Vec3(0, 0, 4)), 2.0, 1e-9);
}

}  // namespace vigo
