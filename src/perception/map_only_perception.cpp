#include "perception/perception_modes.h"

namespace vigo {

void MapOnlyPerception::processFrame(const PerceptionInput& input) {
  if (input.frame != nullptr) map_.integrateDepthFrame(*input.frame);
  for (const DepthFrame* f : input.rig_frames) map_.integrateDepthFrame(*f);
}

}  // namespace vigo
