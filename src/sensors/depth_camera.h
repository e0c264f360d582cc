// The simulated Intel RealSense D435i depth stream: MuJoCo's renderer through an OSMesa
// off-screen context, converted to z-depth in metres, with the seeded stereo noise model.
#pragma once

#include <mujoco/mujoco.h>

#include <cstdint>
#include <memory>
#include <optional>

#include "core/depth_image.h"
#include "core/rng.h"
#include "sensors/depth_noise.h"
#include "sensors/offscreen_view.h"
#include "sim/scenario.h"
#include "sim/world.h"

namespace vigo {

class DepthCamera {
 public:
  // `camera` selects which of the world's depth cameras this is (0: the forward one; the
  // rig's others follow CameraSpec::extra_yaw_deg).
  DepthCamera(World& world, const CameraSpec& spec, std::uint64_t noise_seed, int camera = 0);
  ~DepthCamera();
  DepthCamera(const DepthCamera&) = delete;
  DepthCamera& operator=(const DepthCamera&) = delete;

  // Render the current state of the world (call World::updateKinematics or step first).
  // Noise (if enabled) is drawn from this camera's own generator.
  void render(DepthFrame* frame);
  const CameraIntrinsics& intrinsics() const { return intr_; }
  // Geoms left out of the last frame's draw because they lie wholly outside the view (the
  // image is the same bits without them). setCullingAllowed(false) draws every geom (tests
  // compare the two).
  int lastCulledGeoms() const { return last_culled_; }
  static void setCullingAllowed(bool allowed);

 private:
  World& world_;
  CameraSpec spec_;
  int camera_{0};
  CameraIntrinsics intr_;
  DepthNoiseConfig noise_;
  Rng rng_;
  std::optional<OffscreenView> view_;  // made once the process's GL context exists
  std::vector<std::uint32_t> raw_;     // the depth buffer as read back (24-bit values)
  int last_culled_{0};
};

// Write a depth frame as a 16-bit PNG in millimetres (0 = invalid).
void writeDepthPng(const DepthFrame& frame, const std::string& path);

}  // namespace vigo
