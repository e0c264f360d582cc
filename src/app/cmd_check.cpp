#include <iostream>

#include "app/commands.h"
#include "bench/method_registry.h"
#include "sim/scenario.h"

namespace vigo::app {

std::string configsDirFor(const std::string& suite_file, const std::string& override_dir) {
  return override_dir.empty() ? defaultConfigsDir(suite_file) : override_dir;
}

void addCheckCommand(CLI::App& app, Runner* run) {
  auto* cmd = app.add_subcommand("check", "Validate a suite, its environments and its methods, and print a summary");
  auto suite = std::make_shared<std::string>();
  auto list_envs = std::make_shared<bool>(false);
  auto configs = std::make_shared<std::string>();
  cmd->add_option("suite", *suite, "Suite YAML file (e.g. scenarios/paper.yaml)")->required();
  cmd->add_flag("--list-envs", *list_envs, "Print only the environment names, one a line");
  cmd->add_option("--configs", *configs, "Directory of method configs (default: configs/ beside scenarios/)");
  *run = [=] {
    const SuiteSpec s = loadSuite(*suite);
    if (*list_envs) {
      for (const auto& e : s.environments) std::cout << e.name << "\n";
      return 0;
    }
    const std::string dir = configsDirFor(*suite, *configs);
    for (const auto& m : s.methods) loadMethod(m, dir);  // every method must resolve
    std::cout << "suite " << s.name << " (" << s.file << "): seed " << s.seed << ", " << s.runs << " runs\n";
    int trajectories = 0;
    for (const auto& e : s.environments) {
      int trees = 0;
      for (const auto& sh : e.shapes) trees += sh.name.rfind("tree_", 0) == 0;
      std::cout << "  env " << e.name << ": " << e.numTrajectories() << " trajectories, "
                << e.shapes.size() - trees << " static shapes, " << trees << " forest pillars, "
                << e.moving.size() << " moving obstacles\n";
      trajectories += e.numTrajectories();
    }
    std::cout << "  methods:";
    for (const auto& m : s.methods) std::cout << " " << m;
    std::cout << "\n  camera " << s.camera.width << "x" << s.camera.height << " fx " << s.camera.fx << " at "
              << s.camera.rate_hz << " Hz, noise " << (s.camera.noise ? "d435i" : "none") << "\n";
    std::cout << "  episode: time limit " << s.episode.time_limit_s << " s, freeze timeout "
              << s.episode.freeze_timeout_s << " s, goal tolerance " << s.episode.goal_tolerance_m
              << " m, vehicle " << (s.episode.ideal_vehicle ? "ideal" : "dynamic") << "\n";
    std::cout << "  " << trajectories * s.runs << " trajectories per method, "
              << trajectories * s.runs * static_cast<int>(s.methods.size()) << " episodes\nok\n";
    return 0;
  };
}

}  // namespace vigo::app
