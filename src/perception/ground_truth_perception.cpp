#include "perception/perception_modes.h"

namespace vigo {

GroundTruthPerception::GroundTruthPerception(const PerceptionConfig& config,
                                             const Box3& world_bounds)
    : cfg_(config.ground_truth),
      map_(config.occupancy_map, world_bounds),
      cleaner_(config.region_cleaning, map_) {}

void GroundTruthPerception::processFrame(const PerceptionInput& input) {
  // The view of every camera: the frame's own pose (the state's without a frame), then the rig's.
  std::vector<Iso3> views{cameraPoseFromState(input.state)};
  if (input.frame != nullptr) {
    map_.integrateDepthFrame(*input.frame);
    views.front() = input.frame->world_T_camera;
  }
  for (const DepthFrame* f : input.rig_frames) {
    map_.integrateDepthFrame(*f);
    views.push_back(f->world_T_camera);
  }
  obstacles_.clear();
  for (const DynamicObstacle& o : input.true_moving_obstacles) {
    bool seen = false;
    for (const Iso3& v : views) seen = seen || isInCameraView(o.position, v, cfg_.view);
    if (!seen) continue;
    obstacles_.push_back(o);
    // Free what the obstacle left in the map, as the authors' simulation does with its
    // ground-truth boxes: a margin around it horizontally, from its base to above its top.
    const double base = o.position.z() - 0.5 * o.size.z();
    const double top = o.position.z() + 0.5 * o.size.z() + cfg_.clean_margin_m;
    Box3 region;
    region.center = Vec3(o.position.x(), o.position.y(), 0.5 * (base + top));
    region.size = Vec3(o.size.x() + 2.0 * cfg_.clean_margin_m,
                       o.size.y() + 2.0 * cfg_.clean_margin_m, top - base);
    cleaner_.cleanRegion(region, map_);
  }
}

}  // namespace vigo
