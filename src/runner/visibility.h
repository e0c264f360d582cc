// Whether the true moving obstacles are in the camera's view in a rendered depth frame: ground
// truth evaluation (track-eval's Table I, the failure facts of an episode). It belongs to the
// bench, not to perception, which never sees the ground truth.
#pragma once

#include <vector>

#include "core/depth_image.h"
#include "core/types.h"

namespace vigo {

// A true obstacle is in view when its centre projects into the image within the range and the
// rendered depth at that pixel shows it (not hidden behind static geometry). Table I's test.
std::vector<bool> obstaclesInView(const DepthFrame& frame,
                                  const std::vector<DynamicObstacle>& truth, double range_m);

// The more generous test of the failure facts: in view when any of three points of the
// obstacle's box at its centre height (the centre, and the left and right edges as seen from
// the camera, 80 % of the half width out so that they hit the obstacle itself) projects into
// the image within the camera's valid range and its pixel shows nothing nearer than the
// obstacle (a valid depth no less than the point's depth minus the obstacle's half diagonal
// and 0.3 m).
std::vector<bool> obstaclesVisible(const DepthFrame& frame,
                                   const std::vector<DynamicObstacle>& truth);

}  // namespace vigo
