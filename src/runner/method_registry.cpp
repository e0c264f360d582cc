#include "runner/method_registry.h"

#include <filesystem>
#include <set>
#include <sstream>

#include "perception/perception_modes.h"
#include "planning/ego_planner.h"
#include "planning/straight_line_planner.h"
#include "planning/vigo_planner.h"

namespace vigo {

namespace fs = std::filesystem;

MethodSpec loadMethod(const std::string& name, const std::string& configs_dir) {
  std::vector<ConfigNode> chain;
  std::set<std::string> seen;
  std::string current = name;
  // Follow `base:` links (bounded by the cycle check).
  while (true) {
    const fs::path p = fs::path(configs_dir) / (current + ".yaml");
    std::error_code ec;  // e.g. a name too long for the filesystem: no such method either
    if (!fs::exists(p, ec)) {
      // The method files in name order (perception.yaml is shared by every method, not one).
      std::set<std::string> names;
      if (fs::is_directory(configs_dir, ec))
        for (const auto& e : fs::directory_iterator(configs_dir))
          if (e.path().extension() == ".yaml" && e.path().stem() != "perception")
            names.insert(e.path().stem().string());
      std::string known;
      for (const std::string& n : names) known += (known.empty() ? "" : ", ") + n;
      const std::string who =
          chain.empty() ? "method" : "base method (from " + chain.back().file() + ")";
      throw ConfigError(
          p.string(), 0, "",
          "unknown " + who + " '" + current + "': no such file (known methods: " + known + ")");
    }
    if (!seen.insert(current).second)
      throw ConfigError(p.string(), 0, "base", "cycle of base methods");
    ConfigNode n = loadConfigFile(p.string());
    if (!n.has("planner") && !n.has("base"))
      throw ConfigError(
          p.string(), 0, "planner",
          "'" + current + "' is not a method: it has neither a 'planner' section nor a 'base'");
    n.expectKeys({"base", "description", "planner", "perception", "sensor_rig"});
    chain.push_back(n);
    if (!n.has("base")) break;
    current = n.getString("base");
  }
  // Perception parameters shared by every method (perception.yaml) come first; each method
  // file overrides what it changes.
  YAML::Node merged(YAML::NodeType::Map);
  const fs::path shared = fs::path(configs_dir) / "perception.yaml";
  if (fs::exists(shared)) merged["perception"] = loadConfigFile(shared.string()).yaml();
  for (auto it = chain.rbegin(); it != chain.rend(); ++it) merged = mergeYaml(merged, it->yaml());
  merged.remove("base");
  MethodSpec m;
  m.name = name;
  m.file = chain.front().file();
  m.resolved = merged;
  return m;
}

std::unique_ptr<Planner> makePlanner(const MethodSpec& method) {
  const ConfigNode root = method.node();
  const ConfigNode p = root.at("planner");
  const std::string type = p.getString("type");
  if (type == "straight") return makeStraightLinePlanner(p);
  if (type == "vigo") return makeVigoPlanner(p);
  if (type == "ego") return makeEgoPlanner(p);
  p.at("type").fail("unknown planner type '" + type + "' (expected vigo, ego or straight)");
}

std::unique_ptr<Perception> makeMethodPerception(const MethodSpec& method,
                                                 const Box3& world_bounds) {
  return makePerception(method.node().at("perception"), world_bounds);
}

std::vector<double> rigExtraYawsDeg(const MethodSpec& method) {
  const ConfigNode rig = method.node().child("sensor_rig");
  if (!rig.valid()) return {};
  rig.expectMap();
  rig.expectKeys({"extra_camera_yaw_deg"});
  const ConfigNode list = rig.at("extra_camera_yaw_deg");
  const std::vector<double> yaws = list.asDoubles();
  const auto deg = [](double v) {
    std::ostringstream o;
    o << v;
    return o.str();
  };
  if (yaws.size() > kMaxExtraCameras)
    list.fail("at most " + std::to_string(kMaxExtraCameras) + " extra cameras, got " +
              std::to_string(yaws.size()));
  for (std::size_t i = 0; i < yaws.size(); ++i) {
    if (!(yaws[i] > -180.0 && yaws[i] <= 180.0) || yaws[i] == 0.0)
      list.fail(
          "each yaw is in (-180, 180] degrees and not 0 (the forward camera is always "
          "there), got " +
          std::to_string(yaws[i]));
    for (std::size_t j = 0; j < i; ++j)
      if (yaws[j] == yaws[i]) list.fail("yaw " + deg(yaws[i]) + " given twice");
  }
  return yaws;
}

void validateMethod(const MethodSpec& method, const Box3& world_bounds) {
  (void)makePlanner(method);
  (void)makeMethodPerception(method, world_bounds);
  (void)rigExtraYawsDeg(method);
}

std::string defaultConfigsDir(const std::string& suite_file) {
  // The nearest configs/ folder above the suite file (scenarios/ and configs/ are siblings in
  // the repository; test suites live deeper).
  fs::path dir = fs::absolute(suite_file).parent_path();
  for (int up = 0; up < 6 && !dir.empty(); ++up, dir = dir.parent_path()) {
    if (fs::is_directory(dir / "configs")) return (dir / "configs").string();
    if (dir == dir.parent_path()) break;
  }
#ifdef VIGO_SOURCE_DIR
  return (fs::path(VIGO_SOURCE_DIR) / "configs").string();
#else
  return "configs";
#endif
}

}  // namespace vigo
