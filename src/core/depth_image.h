// A depth frame as the camera delivers it and perception consumes it.
#pragma once

#include <cstdint>
#include <vector>

#include "core/types.h"

namespace vigo {

// Pinhole intrinsics of a depth camera (pixels). Square pixels; principal point (cx, cy).
struct CameraIntrinsics {
  int width{640};
  int height{480};
  double fx{386.2};
  double fy{386.2};
  double cx{320.0};
  double cy{240.0};
  double min_range_m{0.2};
  double max_range_m{10.0};
};

// z-depth in metres along the optical axis, row-major, row 0 at the top of the image;
// 0 marks an invalid pixel. The camera's optical frame has z forward, x right, y down;
// `world_T_camera` maps optical-frame points to the world frame (z up).
struct DepthFrame {
  double time_s{0.0};
  CameraIntrinsics intrinsics;
  Iso3 world_T_camera{Iso3::Identity()};
  std::vector<float> depth_m;  // width * height
  float at(int u, int v) const {
    return depth_m[static_cast<std::size_t>(v) * intrinsics.width + u];
  }
};

// Optical frame of a forward-looking camera on a body: optical z = body x,
// optical x = -body y, optical y = -body z.
inline Mat3 bodyToOpticalRotation() {
  Mat3 r;
  r << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return r;  // columns: optical axes expressed in the body frame
}

}  // namespace vigo
