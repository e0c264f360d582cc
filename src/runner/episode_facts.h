// Recording the failure facts of an episode (EpisodeFacts) from what the episode loop sees:
// per depth frame, which true moving obstacles are in view and which of them perception holds
// among its dynamic obstacles; when a hold begins, the nearest moving obstacle; what ended it.
// A few projections and distances per obstacle and frame: negligible beside a frame's render.
#pragma once

#include <string>
#include <vector>

#include "core/depth_image.h"
#include "core/types.h"
#include "results/episode_result.h"

namespace vigo {

// Matches perception's dynamic obstacles to the true ones one to one, nearest pair first, when
// their centres are within `radius_m` horizontally (ties: lower true index, then lower
// perceived index). Returns, parallel to `truth`, the index of the matched perceived obstacle
// or -1.
std::vector<int> matchDynamicToTruth(const std::vector<DynamicObstacle>& perceived,
                                     const std::vector<DynamicObstacle>& truth,
                                     double radius_m = 1.0);

class FactsRecorder {
 public:
  explicit FactsRecorder(const std::vector<std::string>& mover_names);

  // One perception frame: the rendered frame (and the rig's other cameras' at the same time:
  // in view means in any camera's view), the true moving obstacles at its time (parallel to
  // the names) and the dynamic obstacles perception output after processing it.
  void addFrame(const DepthFrame& frame, const std::vector<const DepthFrame*>& rig_frames,
                const std::vector<DynamicObstacle>& truth,
                const std::vector<DynamicObstacle>& dynamic);
  // The drone began to hold position at time t (no valid trajectory), or flies again.
  void holdBegan(double t, const Vec3& drone, const std::vector<DynamicObstacle>& truth);
  void holdEnded();
  // What ended the episode; `contact_mover` is the index of the moving obstacle hit, or -1.
  void ended(EndEvent event, int contact_mover = -1);

  const EpisodeFacts& facts() const { return facts_; }

 private:
  EpisodeFacts facts_;
};

}  // namespace vigo
