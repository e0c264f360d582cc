// Parameter sweeps for ablations: one parameter (an obstacle speed, an obstacle count, a
// forest density, or any method config key) takes each listed value in turn; every value is
// a complete benchmark of its own database and table.
#pragma once

#include <string>
#include <vector>

#include "core/config.h"
#include "sim/scenario.h"

namespace vigo {

// The most values one sweep may list (each is a complete benchmark; shipped: at most 4).
inline constexpr int kMaxSweepValues = 100;

struct SweepSpec {
  std::string name;
  std::string file;
  std::string suite_file;            // resolved path
  std::vector<std::string> methods;  // empty = the suite's
  int runs{-1};                      // -1 = the suite's
  // obstacle_speed | obstacle_count | forest_density | config
  std::string parameter;
  std::string config_key;  // for `config`: dotted path in the method file, e.g.
                           // planner.dynamic_cost.prediction_horizon_s
  std::vector<YAML::Node> values;
};

// Throws ConfigError naming the file, line and key.
SweepSpec loadSweep(const std::string& path);

// The suite with the parameter at value i (environment parameters), and the method override
// (config parameters; an undefined node otherwise).
SuiteSpec sweepSuite(const SuiteSpec& base, const SweepSpec& sweep, std::size_t i);
YAML::Node sweepOverride(const SweepSpec& sweep, std::size_t i);
std::string sweepValueText(const SweepSpec& sweep, std::size_t i);

}  // namespace vigo
