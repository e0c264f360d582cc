// Every method in the simulator: static courses are flown to the goal without collision; the
// receding horizon makes a difference only when something moves.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "bench/episode_runner.h"

namespace vigo {

namespace {
const std::string kData = std::string(VIGO_SOURCE_DIR) + "/tests/data/";
const std::string kConfigs = std::string(VIGO_SOURCE_DIR) + "/configs";
}  // namespace

TEST(Methods, EachMethodFliesAStaticCourseToItsGoal) {
  const SuiteSpec s = loadSuite(kData + "methods_suite.yaml");
  const EpisodeRunner runner(s, kConfigs);
  for (const std::string m : {"ego", "vigo_no_vision", "vigo_no_rh", "vigo"}) {
    const EpisodeResult r = runner.run("pillars", m, 0, 1);
    EXPECT_EQ(r.outcome, Outcome::Success) << m << ": " << r.reason;
    EXPECT_GT(r.min_clearance_static_m, 0.3) << m;
  }
}

TEST(Methods, RecedingHorizonMattersOnlyWithMovingObstacles) {
  const SuiteSpec s = loadSuite(kData + "methods_suite.yaml");
  const EpisodeRunner runner(s, kConfigs);
  // No moving obstacles: the dynamic cost is zero, both variants fly the same trajectory.
  EXPECT_EQ(runner.run("pillars", "vigo", 0, 1).digest, runner.run("pillars", "vigo_no_rh", 0, 1).digest);
  // A person crossing in view: the prediction cone changes the trajectory, as seen by the
  // vision pipeline and with the true obstacle states.
  EXPECT_NE(runner.run("crossing", "vigo", 0, 1).digest, runner.run("crossing", "vigo_no_rh", 0, 1).digest);
  const std::string dir = ::testing::TempDir() + "/vigo_methods_gt";
  std::filesystem::create_directories(dir);
  std::filesystem::copy(kConfigs, dir, std::filesystem::copy_options::overwrite_existing | std::filesystem::copy_options::recursive);
  std::ofstream(dir + "/vigo_no_rh_gt.yaml") << "base: vigo_no_rh\nperception:\n  mode: ground_truth\n";
  const EpisodeRunner gt(s, dir);
  EXPECT_NE(gt.run("crossing", "vigo_gt", 0, 1).digest, gt.run("crossing", "vigo_no_rh_gt", 0, 1).digest);
}

TEST(Methods, UnknownMethodOrKeyIsAClearError) {
  const SuiteSpec s = loadSuite(kData + "methods_suite.yaml");
  try {
    loadMethod("vigo_turbo", kConfigs);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown method 'vigo_turbo'"), std::string::npos) << e.what();
  }
  // An unknown key in a method variant is named with its file and line.
  const std::string dir = ::testing::TempDir() + "/vigo_methods_cfg";
  std::filesystem::create_directories(dir);
  std::filesystem::copy(kConfigs, dir, std::filesystem::copy_options::overwrite_existing | std::filesystem::copy_options::recursive);
  std::ofstream(dir + "/vigo_typo.yaml") << "base: vigo\nplanner:\n  dynamic_cost:\n    horizon_typo: 3\n";
  const EpisodeRunner runner(s, dir);
  try {
    runner.run("pillars", "vigo_typo", 0, 1);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("horizon_typo"), std::string::npos) << e.what();
  }
}

}  // namespace vigo
