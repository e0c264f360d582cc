#include "perception/perception_modes.h"

namespace vigo {

void MapOnlyPerception::processFrame(const PerceptionInput& input) {
  if (input.frame != nullptr) map_.integrateDepthFrame(*input.frame);
}

}  // namespace vigo
