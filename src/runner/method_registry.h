// Methods are data: configs/<name>.yaml names a planner and a perception mode with their
// parameters. A file may say `base: <other>` to start from another method's file and
// override some of its keys, so a new variant needs no C++ change.
#pragma once

#include <memory>
#include <string>

#include "core/config.h"
#include "perception/perception.h"
#include "planning/planner.h"

namespace vigo {

struct MethodSpec {
  std::string name;
  std::string file;     // the method's own file
  YAML::Node resolved;  // after applying every `base:`
  std::string settings() const { return yamlToString(resolved); }
  ConfigNode node() const { return ConfigNode(resolved, file, ""); }
};

// Loads configs_dir/<name>.yaml (and its bases). Throws ConfigError for an unknown method,
// a cycle of bases, or an unknown top-level key.
MethodSpec loadMethod(const std::string& name, const std::string& configs_dir);

std::unique_ptr<Planner> makePlanner(const MethodSpec& method);
std::unique_ptr<Perception> makeMethodPerception(const MethodSpec& method,
                                                 const Box3& world_bounds);

// The yaws of the method's extra depth cameras (its `sensor_rig: extra_camera_yaw_deg`, in
// degrees, counter-clockwise from the forward camera), empty for the single camera of every
// suite. Throws ConfigError for a yaw out of (-180, 180], a 0 or repeated yaw, or more than
// kMaxExtraCameras.
inline constexpr std::size_t kMaxExtraCameras = 5;
std::vector<double> rigExtraYawsDeg(const MethodSpec& method);

// Builds the method's planner and perception (for a world of `world_bounds`) and reads its
// rig, so that a bad key or value is a ConfigError before anything runs or is written.
void validateMethod(const MethodSpec& method, const Box3& world_bounds);

// Where configs/ is: next to the suite's scenarios/ folder if present, else the source tree.
std::string defaultConfigsDir(const std::string& suite_file);

}  // namespace vigo
