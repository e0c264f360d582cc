// Every method in the simulator: static courses are flown to the goal without collision; the
// receding horizon makes a difference only when something moves.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>

#include "config_copy.h"
#include "runner/episode_runner.h"

namespace vigo {

namespace {
const std::string kData = std::string(VIGO_SOURCE_DIR) + "/tests/data/";
const std::string kConfigs = std::string(VIGO_SOURCE_DIR) + "/configs";
}  // namespace

TEST(Methods, EachMethodFliesAStaticCourseToItsGoal) {
  const SuiteSpec s = loadSuite(kData + "methods_suite.yaml");
  const EpisodeRunner runner(s, kConfigs);
  for (const std::string m :
       {"ego", "vigo_no_vision", "vigo_no_rh", "vigo", "vigo_plus", "vigo_fake"}) {
    const EpisodeResult r = runner.run("pillars", m, 0, 1);
    EXPECT_EQ(r.outcome, Outcome::Success) << m << ": " << r.reason;
    EXPECT_GT(r.min_clearance_static_m, 0.3) << m;
  }
}

TEST(Methods, RecedingHorizonMattersOnlyWithMovingObstacles) {
  const SuiteSpec s = loadSuite(kData + "methods_suite.yaml");
  const EpisodeRunner runner(s, kConfigs);
  // No moving obstacles: the dynamic cost is zero, both variants fly the same trajectory.
  EXPECT_EQ(runner.run("pillars", "vigo", 0, 1).digest,
            runner.run("pillars", "vigo_no_rh", 0, 1).digest);
  // A person crossing in view: the prediction cone changes the trajectory, as seen by the
  // vision pipeline and with the true obstacle states.
  EXPECT_NE(runner.run("crossing", "vigo", 0, 1).digest,
            runner.run("crossing", "vigo_no_rh", 0, 1).digest);
  const std::string dir = test::copyOfShippedConfigs("vigo_methods_gt");
  std::ofstream(dir + "/vigo_no_rh_fake.yaml")
      << "base: vigo_no_rh\nperception:\n  mode: ground_truth\n"
         "  ground_truth:\n    view_fov_rad: 3.141592653589793\n";
  const EpisodeRunner gt(s, dir);
  EXPECT_NE(gt.run("crossing", "vigo_fake", 0, 1).digest,
            gt.run("crossing", "vigo_no_rh_fake", 0, 1).digest);
}

namespace {
// Every leaf of a resolved method configuration as "dotted.key" -> its YAML text.
void flatten(const YAML::Node& n, const std::string& prefix,
             std::map<std::string, std::string>* out) {
  if (n.IsMap()) {
    for (const auto& kv : n)
      flatten(
          kv.second,
          prefix.empty() ? kv.first.as<std::string>() : prefix + "." + kv.first.as<std::string>(),
          out);
  } else {
    (*out)[prefix] = yamlToString(n);
  }
}
// The keys whose values differ between two methods (present in one only, or different).
std::set<std::string> differingKeys(const std::string& a, const std::string& b) {
  std::map<std::string, std::string> fa, fb;
  flatten(loadMethod(a, kConfigs).resolved, "", &fa);
  flatten(loadMethod(b, kConfigs).resolved, "", &fb);
  std::set<std::string> out;
  for (const auto& [k, v] : fa)
    if (!fb.count(k) || fb.at(k) != v) out.insert(k);
  for (const auto& [k, v] : fb)
    if (!fa.count(k)) out.insert(k);
  out.erase("description");
  return out;
}
}  // namespace

// The paper's ablations change exactly what the paper names (Table II): "w/o Vision" turns off
// the vision detection (the occupancy map alone), "w/o RH" the receding horizon of the
// dynamic cost.
TEST(Methods, EachAblationDiffersFromVigoInExactlyWhatThePaperNames) {
  EXPECT_EQ(differingKeys("vigo", "vigo_no_vision"), (std::set<std::string>{"perception.mode"}));
  EXPECT_EQ(differingKeys("vigo", "vigo_no_rh"),
            (std::set<std::string>{"planner.dynamic_cost.use_prediction"}));
  // The authors' simulated detector: the true obstacles in a +-90 deg, 7 m cone, nothing else.
  EXPECT_EQ(differingKeys("vigo", "vigo_fake"),
            (std::set<std::string>{"perception.mode", "perception.ground_truth.view_fov_rad"}));
}

// vigo_plus is vigo with our additions, each behind its own key: every key its file sets
// changes a value of vigo's (no key is a no-op), and nothing else differs.
TEST(Methods, VigoPlusSetsOnlyKeysThatChangeVigo) {
  std::map<std::string, std::string> own;
  const ConfigNode file = loadConfigFile(kConfigs + "/vigo_plus.yaml");
  YAML::Node body = YAML::Clone(file.yaml());
  body.remove("base");
  body.remove("description");
  flatten(body, "", &own);
  std::set<std::string> own_keys;
  for (const auto& [k, v] : own) own_keys.insert(k);
  EXPECT_EQ(differingKeys("vigo", "vigo_plus"), own_keys);
  EXPECT_GT(own_keys.size(), 20u);
}

TEST(Methods, UnknownMethodOrKeyIsAClearError) {
  const SuiteSpec s = loadSuite(kData + "methods_suite.yaml");
  try {
    loadMethod("vigo_turbo", kConfigs);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown method 'vigo_turbo'"), std::string::npos)
        << e.what();
    // The known methods in name order, without the shared perception file.
    EXPECT_NE(std::string(e.what()).find("(known methods: ego, straight, "), std::string::npos)
        << e.what();
    EXPECT_EQ(std::string(e.what()).find("perception"), std::string::npos) << e.what();
  }
  // An unknown key in a method variant is named with its file and line.
  const std::string dir = test::copyOfShippedConfigs("vigo_methods_cfg");
  std::ofstream(dir + "/vigo_typo.yaml")
      << "base: vigo\nplanner:\n  dynamic_cost:\n    horizon_typo: 3\n";
  const EpisodeRunner runner(s, dir);
  try {
    runner.run("pillars", "vigo_typo", 0, 1);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("horizon_typo"), std::string::npos) << e.what();
  }
}

TEST(Methods, ASensorRigIsReadFromTheMethodAndCheckedNamingItsKey) {
  EXPECT_TRUE(rigExtraYawsDeg(loadMethod("vigo_plus", kConfigs)).empty());
  EXPECT_EQ(rigExtraYawsDeg(loadMethod("vigo_plus_rig", kConfigs)),
            (std::vector<double>{75.0, -75.0}));
  const std::string dir = test::copyOfShippedConfigs("vigo_rig_cfg");
  const std::vector<std::pair<std::string, std::string>> bad{
      {"extra_camera_yaw_deg: [0]", "not 0"},
      {"extra_camera_yaw_deg: [200]", "(-180, 180]"},
      {"extra_camera_yaw_deg: [60, 60]", "given twice"},
      {"extra_camera_yaw_deg: [10, 20, 30, 40, 50, 60]", "at most 5"},
      {"extra_camera_yaw_deg: 60", "list of numbers"},
      {"extra_camera_yaws: [60]", "extra_camera_yaws"}};
  for (const auto& [body, expected] : bad) {
    std::ofstream(dir + "/vigo_bad_rig.yaml") << "base: vigo\nsensor_rig:\n  " << body << "\n";
    try {
      rigExtraYawsDeg(loadMethod("vigo_bad_rig", dir));
      ADD_FAILURE() << body;
    } catch (const ConfigError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(expected), std::string::npos) << what;
      EXPECT_NE(what.find("vigo_bad_rig.yaml"), std::string::npos) << what;
    }
  }
}

// A rig's episode is as deterministic as any other, and its other cameras are used: their
// frames change the map, so the flown trajectory differs from the single camera's.
TEST(Methods, ARigEpisodeIsDeterministicAndUsesItsCameras) {
  const SuiteSpec s = loadSuite(kData + "methods_suite.yaml");
  const EpisodeRunner runner(s, kConfigs);
  const EpisodeResult a = runner.run("pillars", "vigo_plus_rig", 0, 1);
  const EpisodeResult b = runner.run("pillars", "vigo_plus_rig", 0, 1);
  EXPECT_EQ(a.digest, b.digest);
  const EpisodeResult single = runner.run("pillars", "vigo_plus", 0, 1);
  EXPECT_NE(a.digest, single.digest);
  EXPECT_EQ(a.outcome, Outcome::Success) << a.reason;
}

TEST(Methods, ARunnerKeepsTheConfigurationItFirstReadAndHandsOutCopies) {
  // A method file edited while a runner is in use (a long bench) does not change what the
  // runner flies: the experiment's settings were recorded from the first read. A new runner
  // reads the file again. What the runner hands out is a copy.
  const SuiteSpec s = loadSuite(kData + "tiny_suite.yaml");
  const std::string dir = test::copyOfShippedConfigs("vigo_methods_kept");
  const auto write = [&](double horizon) {
    std::ofstream(dir + "/vigo_edited.yaml")
        << "base: vigo\nplanner:\n  dynamic_cost:\n    check_horizon_s: " << horizon << "\n";
  };
  const auto horizon = [](const MethodSpec& m) {
    return m.resolved["planner"]["dynamic_cost"]["check_horizon_s"].as<double>();
  };
  write(1.5);
  const EpisodeRunner runner(s, dir);
  MethodSpec first = runner.method("vigo_edited");
  EXPECT_EQ(horizon(first), 1.5);
  write(2.5);
  EXPECT_EQ(horizon(runner.method("vigo_edited")), 1.5);
  EXPECT_EQ(horizon(EpisodeRunner(s, dir).method("vigo_edited")), 2.5);
  first.resolved["planner"]["dynamic_cost"]["check_horizon_s"] = 9.0;
  EXPECT_EQ(horizon(runner.method("vigo_edited")), 1.5);
}

}  // namespace vigo
