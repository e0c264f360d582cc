#include <iostream>
#include <set>
#include <sstream>

#include "app/commands.h"
#include "runner/method_registry.h"
#include "sim/scenario.h"

namespace vigo::app {

namespace {
std::string speedText(double lo, double hi) {
  std::ostringstream s;
  s << lo;
  if (hi != lo) s << "-" << hi;
  s << " m/s";
  return s.str();
}

// The suite's `moving:` override, e.g. "every moving obstacle at 0.5 m/s, turn 0.8 rad/s".
std::string overrideSummary(const MovingOverride& o) {
  std::ostringstream s;
  s << "every moving obstacle";
  if (o.speed_min) s << " at " << speedText(*o.speed_min, *o.speed_max);
  if (o.turn_rate_rad_s) s << ", turn " << *o.turn_rate_rad_s << " rad/s";
  if (o.leg_timing) s << ", legs " << legTimingName(*o.leg_timing);
  return s.str();
}

// How the people of an environment walk, after the override: the distinct settings.
std::string walkingSummary(const EnvironmentSpec& e) {
  std::set<std::string> kinds;
  for (const auto& m : e.moving) {
    std::ostringstream s;
    s << speedText(m.speed_min, m.speed_max) << ", turn " << m.turn_rate_rad_s << " rad/s, legs "
      << legTimingName(m.leg_timing);
    kinds.insert(s.str());
  }
  std::string out;
  for (const auto& k : kinds) out += (out.empty() ? "" : "; ") + k;
  return out;
}
}  // namespace

std::string configsDirFor(const std::string& suite_file, const std::string& override_dir) {
  return override_dir.empty() ? defaultConfigsDir(suite_file) : override_dir;
}

void addCheckCommand(CLI::App& app, Runner* run) {
  auto* cmd = app.add_subcommand(
      "check", "Validate a suite, its environments and its methods, and print a summary");
  auto suite = std::make_shared<std::string>();
  auto list_envs = std::make_shared<bool>(false);
  auto configs = std::make_shared<std::string>();
  cmd->add_option("suite", *suite, "Suite YAML file (e.g. scenarios/paper.yaml)")->required();
  cmd->add_flag("--list-envs", *list_envs, "Print only the environment names, one a line");
  cmd->add_option("--configs", *configs,
                  "Directory of method configs (default: configs/ beside scenarios/)");
  *run = [=] {
    const SuiteSpec s = loadSuite(*suite);
    if (*list_envs) {
      for (const auto& e : s.environments) std::cout << e.name << "\n";
      return 0;
    }
    const std::string dir = configsDirFor(*suite, *configs);
    // Every method must resolve, and its planner, perception and rig must build.
    for (const auto& m : s.methods) {
      const MethodSpec spec = loadMethod(m, dir);
      if (!s.environments.empty()) validateMethod(spec, s.environments.front().bounds());
    }
    std::cout << "suite " << s.name << " (" << s.file << "): seed " << s.seed << ", " << s.runs
              << " runs\n";
    std::cout << "  moving: "
              << (s.moving.empty() ? "as each environment says" : overrideSummary(s.moving))
              << "\n";
    int trajectories = 0;
    for (const auto& e : s.environments) {
      int trees = 0;
      for (const auto& sh : e.shapes) trees += sh.name.rfind("tree_", 0) == 0;
      std::cout << "  env " << e.name << ": " << e.numTrajectories() << " trajectories, "
                << e.shapes.size() - trees << " static shapes, " << trees << " forest pillars, "
                << e.moving.size() << " moving obstacles";
      if (!e.moving.empty()) std::cout << " (" << walkingSummary(e) << ")";
      std::cout << "\n";
      trajectories += e.numTrajectories();
    }
    std::cout << "  methods:";
    for (const auto& m : s.methods) std::cout << " " << m;
    std::cout << "\n  camera " << s.camera.width << "x" << s.camera.height << " fx " << s.camera.fx
              << " at " << s.camera.rate_hz << " Hz, noise " << (s.camera.noise ? "d435i" : "none")
              << "\n";
    std::cout << "  episode: time limit " << s.episode.time_limit_s << " s, freeze timeout "
              << s.episode.freeze_timeout_s << " s, goal tolerance " << s.episode.goal_tolerance_m
              << " m, vehicle " << (s.episode.ideal_vehicle ? "ideal" : "dynamic") << "\n";
    std::cout << "  " << trajectories * s.runs << " trajectories per method, "
              << trajectories * s.runs * static_cast<int>(s.methods.size()) << " episodes\nok\n";
    return 0;
  };
}

}  // namespace vigo::app
