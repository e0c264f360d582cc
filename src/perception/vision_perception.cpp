#include "perception/perception_modes.h"

namespace vigo {

VisionPerception::VisionPerception(const PerceptionConfig& config, const Box3& world_bounds)
    : map_(config.occupancy_map, world_bounds),
      detector_(config.udepth_detector),
      fusion_(config.map_depth_fusion),
      tracker_(config.tracker, config.dynamic_filter),
      cleaner_(config.region_cleaning, map_) {}

// The four steps of the vision-aided 3D dynamic map, after the map update.
void VisionPerception::processFrame(const PerceptionInput& input) {
  if (input.frame == nullptr) return;
  const DepthFrame& frame = *input.frame;
  map_.integrateDepthFrame(frame);
  proposals_ = detector_.detect(frame);
  fused_ = fusion_.refine(proposals_, map_, &cleaner_, frame.world_T_camera.translation());
  fusion_.refineFootprints(fused_, frame);
  std::vector<Box3> boxes;
  std::vector<ViewCut> cuts;
  boxes.reserve(fused_.size());
  cuts.reserve(fused_.size());
  for (const FusedObstacle& f : fused_) {
    boxes.push_back(f.box);
    const RegionProposal& p = f.proposal;
    cuts.push_back({p.u_min, frame.intrinsics.width - 1 - p.u_max, p.v_min,
                    frame.intrinsics.height - 1 - p.v_max});
  }
  tracker_.update(boxes, frame.time_s, frame.world_T_camera.translation(), &cuts);
  for (const Track& t : tracker_.tracks())
    if (t.vote.dynamic) cleaner_.cleanHistory(t.box_history, map_);
}

}  // namespace vigo
