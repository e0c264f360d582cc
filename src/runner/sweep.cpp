#include "runner/sweep.h"

#include <filesystem>
#include <sstream>

namespace vigo {

namespace fs = std::filesystem;

SweepSpec loadSweep(const std::string& path) {
  const ConfigNode root = loadConfigFile(path);
  root.expectKeys(
      {"name", "description", "suite", "methods", "runs", "parameter", "key", "values"});
  SweepSpec s;
  s.file = path;
  s.name = root.getString("name");
  const ConfigNode suite = root.at("suite");
  const fs::path sp = fs::path(path).parent_path() / suite.asString();
  std::error_code ec;  // e.g. a name too long for the filesystem: not there either
  if (!fs::exists(sp, ec)) suite.fail("suite file '" + sp.string() + "' does not exist");
  s.suite_file = sp.lexically_normal().string();
  if (root.has("methods"))
    for (const auto& m : root.at("methods").elements()) s.methods.push_back(m.asString());
  s.runs = root.getIntInRange("runs", 1, limits::kMaxRuns, -1);
  const ConfigNode param = root.at("parameter");
  s.parameter = param.asString();
  if (s.parameter != "obstacle_speed" && s.parameter != "obstacle_count" &&
      s.parameter != "forest_density" && s.parameter != "config")
    param.fail("unknown parameter '" + s.parameter +
               "' (expected obstacle_speed, obstacle_count, forest_density or config)");
  if (s.parameter == "config") {
    s.config_key = root.getString("key");
    if (s.config_key.empty() || s.config_key.find("..") != std::string::npos)
      root.at("key").fail(
          "expected a dotted key path such as planner.dynamic_cost.prediction_horizon_s");
  } else if (root.has("key")) {
    root.at("key").fail("'key' is only for parameter: config");
  }
  const ConfigNode values = root.at("values");
  values.expectSequence();
  if (values.yaml().size() > static_cast<std::size_t>(kMaxSweepValues))
    values.fail("expected at most " + std::to_string(kMaxSweepValues) + " values, got " +
                std::to_string(values.yaml().size()));
  for (const auto& v : values.elements()) {
    if (s.parameter == "obstacle_speed" && !(v.asDouble() > 0)) v.fail("expected a positive speed");
    if (s.parameter == "obstacle_count" && v.asInt() < 0) v.fail("expected a count >= 0");
    if (s.parameter == "forest_density" && (v.asDouble() < 0 || v.asDouble() > 2))
      v.fail("expected a density in [0, 2]");
    s.values.push_back(YAML::Clone(v.yaml()));
  }
  if (s.values.empty()) values.fail("expected at least one value");
  return s;
}

SuiteSpec sweepSuite(const SuiteSpec& base, const SweepSpec& sweep, std::size_t i) {
  SuiteSpec s = base;
  const YAML::Node& v = sweep.values.at(i);
  for (auto& env : s.environments) {
    if (sweep.parameter == "obstacle_speed") setObstacleSpeed(env, v.as<double>());
    if (sweep.parameter == "obstacle_count") setObstacleCount(env, v.as<int>());
    if (sweep.parameter == "forest_density") setForestDensity(env, v.as<double>());
  }
  return s;
}

YAML::Node sweepOverride(const SweepSpec& sweep, std::size_t i) {
  if (sweep.parameter != "config") return YAML::Node();
  // planner.dynamic_cost.horizon: v  ->  {planner: {dynamic_cost: {horizon: v}}}
  std::vector<std::string> parts;
  std::stringstream ss(sweep.config_key);
  std::string part;
  while (std::getline(ss, part, '.')) parts.push_back(part);
  YAML::Node node = YAML::Clone(sweep.values.at(i));
  for (auto it = parts.rbegin(); it != parts.rend(); ++it) {
    YAML::Node parent(YAML::NodeType::Map);
    parent[*it] = node;
    node = parent;
  }
  return node;
}

std::string sweepValueText(const SweepSpec& sweep, std::size_t i) {
  return YAML::Dump(sweep.values.at(i));
}

}  // namespace vigo
