// One episode is one function call with no hidden state:
// (suite settings, environment, method, run, goal) -> EpisodeResult, in simulated lockstep.
#pragma once

#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/depth_image.h"
#include "results/episode_result.h"
#include "runner/method_registry.h"
#include "sim/scenario.h"
#include "sim/world.h"

namespace vigo {

// What an episode can record besides its result (for dumps, videos and maps).
struct TraceSample {
  double t{0};
  Vec3 position{Vec3::Zero()};
  Vec3 velocity{Vec3::Zero()};
  double yaw{0};
  Vec3 setpoint{Vec3::Zero()};
  bool holding{false};
};

struct EpisodeTrace {
  std::vector<TraceSample> samples;  // at odometry rate
  Vec3 start{Vec3::Zero()}, goal{Vec3::Zero()};
};

struct EpisodeOptions {
  EpisodeTrace* trace{nullptr};
  // Called for every rendered depth frame (e.g. to dump it); nullptr = none.
  std::function<void(int index, const DepthFrame&)> on_frame;
  // Called after perception has processed each frame (e.g. to evaluate tracking against the
  // ground truth in `input.true_moving_obstacles`); nullptr = none.
  std::function<void(const PerceptionInput& input, const Perception& perception)> on_perception;
  // Called once per depth frame after the planner has ticked at that time, with everything a
  // picture of the episode needs (videos); nullptr = none.
  std::function<void(const DepthFrame& frame, World& world, const Perception& perception,
                     const Planner& planner)>
      on_view;
  // Called after every planner tick with what the planner was given (e.g. to record the
  // planning problems of an episode); nullptr = none.
  std::function<void(const PlannerInput& input, const Planner& planner,
                     const Perception& perception)>
      on_planner_tick;
};

class EpisodeRunner {
 public:
  EpisodeRunner(const SuiteSpec& suite, std::string configs_dir);
  // Runs one episode. Throws ConfigError for an unknown environment, method or goal index.
  EpisodeResult run(const std::string& env, const std::string& method, int run, int goal,
                    const EpisodeOptions& options = {}) const;
  const SuiteSpec& suite() const { return suite_; }
  // Keys merged into every method's resolved configuration (parameter sweeps), e.g.
  // {planner: {dynamic_cost: {prediction_horizon_s: 1.0}}}.
  void setMethodOverride(const YAML::Node& override_node) {
    override_ = YAML::Clone(override_node);
  }
  // The method's configuration (with the override). A method's files are read at its first
  // use and kept for the runner's life: `vigo bench` reads them before it records the
  // experiment's settings and starts its workers, so an edit of a config file during a run
  // cannot change later episodes of an experiment recorded with the old settings. A fresh
  // runner reads the files again.
  MethodSpec method(const std::string& name) const;
  const std::string& configsDir() const { return configs_dir_; }

 private:
  const SuiteSpec& suite_;
  std::string configs_dir_;
  YAML::Node override_;
  mutable std::mutex loaded_mutex_;
  mutable std::map<std::string, MethodSpec> loaded_;  // as read, before the override
};

// Digest of a flown trajectory: FNV-1a 64 over the odometry samples and the outcome.
class TrajectoryDigest {
 public:
  void add(double v);
  void add(const Vec3& v) { add(v.x()), add(v.y()), add(v.z()); }
  std::string hex() const;

 private:
  std::uint64_t h_{0xcbf29ce484222325ULL};
};

}  // namespace vigo
