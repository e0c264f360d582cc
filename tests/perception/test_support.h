// Shared helpers for the perception tests: the shipped configuration and a test world.
#pragma once

#include <string>

#include "core/config.h"
#include "perception/perception_modes.h"
#include "synthetic_scene.h"

namespace vigo::test {

inline ConfigNode shippedPerceptionConfig() {
  return loadConfigFile(std::string(VIGO_SOURCE_DIR) + "/configs/perception.yaml");
}

inline PerceptionConfig shippedPerceptionStruct() {
  return PerceptionConfig::fromConfig(shippedPerceptionConfig());
}

// The perception of vigo_plus: the shipped file with configs/vigo_plus.yaml's perception
// section merged over it (our additions on). Tests of those additions use this one.
inline ConfigNode plusPerceptionConfig() {
  const ConfigNode shared = shippedPerceptionConfig();
  const ConfigNode plus = loadConfigFile(std::string(VIGO_SOURCE_DIR) + "/configs/vigo_plus.yaml");
  return ConfigNode(mergeYaml(shared.yaml(), plus.at("perception").yaml()), plus.file(),
                    "perception");
}

inline PerceptionConfig plusPerceptionStruct() {
  return PerceptionConfig::fromConfig(plusPerceptionConfig());
}

// The world box of the test scenes: x in [-2, 18], y in [-6, 6], z in [0, 3].
inline Box3 testWorld() { return makeBox(Vec3(-2, -6, 0), Vec3(18, 6, 3)); }

// The ground slab under the test world (its top face is z = 0).
inline Box3 groundSlab() { return makeBox(Vec3(-2, -6, -0.5), Vec3(18, 6, 0.0)); }

}  // namespace vigo::test
