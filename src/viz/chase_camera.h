// An RGB view of the world from behind and above the drone, for videos of an episode. It
// renders through the process's one OSMesa context (created by DepthCamera) into its own
// off-screen buffer; unlike the depth camera it shows the drone's own geoms.
#pragma once

#include <mujoco/mujoco.h>

#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "core/types.h"
#include "sensors/offscreen_view.h"
#include "sim/world.h"

namespace vigo {

struct ChaseCameraSpec {
  int width{640}, height{480};
  double distance_m{4.5};       // from the look-at point
  double elevation_deg{-28.0};  // negative: looking down
  double lookat_ahead_m{1.0};   // look-at point this far ahead of the drone along its heading
};

class ChaseCamera {
 public:
  // Needs a current OpenGL context: construct it after a DepthCamera of the same process
  // (inside EpisodeOptions::on_view that is always the case). Throws MujocoError otherwise.
  ChaseCamera(World& world, const ChaseCameraSpec& spec = {});
  ~ChaseCamera();
  ChaseCamera(const ChaseCamera&) = delete;
  ChaseCamera& operator=(const ChaseCamera&) = delete;

  // Render the current state of the world looking at `drone` along `yaw` (rad) into a BGR
  // image of the spec's size.
  void render(const Vec3& drone, double yaw, cv::Mat* bgr);
  // Pixel (column, row; top-left origin) of a world point in the last render; nullopt when it
  // is behind the near plane.
  std::optional<cv::Point2d> project(const Vec3& p) const;
  const ChaseCameraSpec& spec() const { return spec_; }
  const World& world() const { return world_; }

 private:
  World& world_;
  ChaseCameraSpec spec_;
  std::optional<OffscreenView> view_;
  mjvGLCamera gl_{};  // the camera of the last render
  std::vector<unsigned char> rgb_;
};

}  // namespace vigo
