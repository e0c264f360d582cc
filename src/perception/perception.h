// The perception interface of the lockstep loop: one depth frame in, the static map and the
// list of moving obstacles out (paper Sec. III-A).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/depth_image.h"
#include "core/map_view.h"
#include "core/types.h"

namespace vigo {

// Everything perception receives for one frame. `true_moving_obstacles` is the simulator's
// ground truth at frame time; real perception must not use it (only the `ground_truth`
// mode does, for ablations and tests, and the evaluator compares against it).
struct PerceptionInput {
  const DepthFrame* frame{nullptr};
  VehicleState state;  // vehicle state at frame time
  std::vector<DynamicObstacle> true_moving_obstacles;
};

class Perception {
 public:
  virtual ~Perception() = default;
  virtual void processFrame(const PerceptionInput& input) = 0;
  // The static occupancy map (valid for the lifetime of this object).
  virtual const StaticMapView& staticMap() const = 0;
  // Confirmed moving obstacles as of the last processed frame.
  virtual std::vector<DynamicObstacle> dynamicObstacles() const = 0;
};

}  // namespace vigo
