// The planner sections of the shipped method files, with their `base:` chain merged
// (configs/vigo.yaml is the paper's method; configs/vigo_plus.yaml adds our options).
#pragma once

#include <string>

#include "core/config.h"

namespace vigo::testing {

inline ConfigNode shippedPlannerYaml(const std::string& method) {
  const std::string dir = std::string(VIGO_SOURCE_DIR) + "/configs/";
  const ConfigNode file = loadConfigFile(dir + method + ".yaml");
  if (!file.has("base")) return file.at("planner");
  const ConfigNode base = shippedPlannerYaml(file.getString("base"));
  if (!file.has("planner")) return base;
  return ConfigNode(mergeYaml(base.yaml(), file.at("planner").yaml()), file.file(), "planner");
}

}  // namespace vigo::testing
