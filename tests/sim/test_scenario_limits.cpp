// What one input may ask for: at each limit the file loads, one past it the error names the
// key and the limit (sim/scenario.h, namespace limits).
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "sim/scenario.h"

namespace vigo {

namespace {

// An environment with `goals` goals on a line, `shapes` thin walls far from them, `moving`
// crossing people and one patrol with `waypoints` waypoints, in a world `extent` m long.
std::string environment(int goals, int shapes = 1, int moving = 1, int waypoints = 2,
                        double extent = 200, const std::string& forest = "") {
  std::ostringstream s;
  s << "name: e\nbounds: {min: [0, -10, 0], max: [" << extent
    << ", 10, 3]}\nstart: [0.5, 0]\ngoals:\n";
  for (int i = 1; i <= goals; ++i) s << "  - [" << 0.5 + 1.5 * i << ", 0]\n";
  s << "static:\n";
  for (int i = 0; i < shapes; ++i)
    s << "  - {type: box, center: [" << 0.1 * i << ", 9, 1], size: [0.05, 0.05, 1]}\n";
  s << "moving:\n";
  for (int i = 0; i < moving; ++i) s << "  - {pattern: crossing, from: [1, -8], to: [1, -7]}\n";
  s << "  - {pattern: patrol, waypoints: [";
  for (int i = 0; i < waypoints; ++i) s << (i ? ", " : "") << "[" << 0.1 * i << ", -5]";
  s << "]}\n" << forest;
  return s.str();
}

EnvironmentSpec load(const std::string& text) {
  return parseEnvironment(parseConfigText(text, "limits.yaml"));
}

// Loading must fail with a ConfigError under `key` whose message has every fragment.
void expectRefused(const std::string& text, const std::string& key,
                   const std::vector<std::string>& fragments) {
  try {
    load(text);
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
    for (const auto& f : fragments)
      EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << e.what();
  }
}

}  // namespace

TEST(ScenarioLimits, Goals) {
  EXPECT_EQ(load(environment(limits::kMaxGoals)).numTrajectories(), limits::kMaxGoals);
  expectRefused(environment(limits::kMaxGoals + 1), "goals", {"at most 100 goals", "got 101"});
}

TEST(ScenarioLimits, StaticShapes) {
  EXPECT_EQ(load(environment(1, limits::kMaxStaticShapes)).shapes.size(),
            std::size_t(limits::kMaxStaticShapes));
  expectRefused(environment(1, limits::kMaxStaticShapes + 1), "static",
                {"at most 1000 static shapes"});
}

TEST(ScenarioLimits, MovingObstacles) {
  // `moving` has the crossing people plus one patrol.
  EXPECT_EQ(load(environment(1, 1, limits::kMaxMovingObstacles - 1)).moving.size(),
            std::size_t(limits::kMaxMovingObstacles));
  expectRefused(environment(1, 1, limits::kMaxMovingObstacles), "moving",
                {"at most 100 moving obstacles"});
}

TEST(ScenarioLimits, Waypoints) {
  EXPECT_EQ(load(environment(1, 1, 1, limits::kMaxWaypoints)).moving.back().waypoints.size(),
            std::size_t(limits::kMaxWaypoints));
  expectRefused(environment(1, 1, 1, limits::kMaxWaypoints + 1), "moving[1].waypoints",
                {"at most 100 waypoints"});
}

TEST(ScenarioLimits, WorldExtent) {
  EXPECT_NO_THROW(load(environment(1, 1, 1, 2, limits::kMaxWorldExtentM)));
  expectRefused(environment(1, 1, 1, 2, limits::kMaxWorldExtentM + 1), "bounds",
                {"at most 1000 m"});
}

TEST(ScenarioLimits, ForestTrees) {
  // A 100 x 10 m region: density 0.5 asks for exactly 500 pillars, 0.501 for 501.
  const std::string region =
      "forest: {region: {min: [100, -5], max: [200, 5]}, radius: 0.1, min_spacing: 0.05, ";
  EXPECT_NO_THROW(load(environment(1, 1, 1, 2, 200, region + "density: 0.5}\n")));
  expectRefused(environment(1, 1, 1, 2, 200, region + "density: 0.501}\n"), "forest.density",
                {"501 pillars", "at most 500"});
  // A sweep's density is checked when the forest is regenerated.
  EnvironmentSpec env = load(environment(1, 1, 1, 2, 200, region + "density: 0.1}\n"));
  EXPECT_NO_THROW(setForestDensity(env, 0.5));
  EXPECT_THROW(setForestDensity(env, 0.501), ConfigError);
}

TEST(ScenarioLimits, Runs) {
  // loadSuite resolves environments beside the file: write into a temporary copy of tests/data.
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("vigo_limits_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  fs::copy_file(std::string(VIGO_SOURCE_DIR) + "/tests/data/wall_env.yaml", dir / "wall_env.yaml",
                fs::copy_options::overwrite_existing);
  const auto write = [&](int runs) {
    const fs::path p = dir / ("suite_" + std::to_string(runs) + ".yaml");
    std::ofstream(p) << "name: t\nruns: " << runs << "\nenvironments: [wall_env.yaml]\n";
    return p.string();
  };
  EXPECT_EQ(loadSuite(write(limits::kMaxRuns)).runs, limits::kMaxRuns);
  try {
    loadSuite(write(limits::kMaxRuns + 1));
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "runs");
    EXPECT_NE(std::string(e.what()).find("[1, 1000]"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace vigo

namespace vigo {

// Found by fuzz_sweep: a file name too long for the filesystem made std::filesystem throw
// (exit 1) instead of the bad-input error naming the key.
TEST(ScenarioLimits, EnvironmentNameTooLongIsMissing) {
  namespace fs = std::filesystem;
  const fs::path p =
      fs::temp_directory_path() / ("vigo_long_name_" + std::to_string(::getpid()) + ".yaml");
  std::ofstream(p) << "name: t\nenvironments: [" << std::string(300, 'x') << ".yaml]\n";
  try {
    loadSuite(p.string());
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "environments[0]") << e.what();
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
  fs::remove(p);
}

}  // namespace vigo
