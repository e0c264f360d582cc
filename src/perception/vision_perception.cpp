#include <algorithm>

#include "perception/perception_modes.h"

namespace vigo {

VisionPerception::VisionPerception(const PerceptionConfig& config, const Box3& world_bounds)
    : map_(config.occupancy_map, world_bounds),
      detector_(config.udepth_detector),
      fusion_(config.map_depth_fusion),
      tracker_(config.tracker, config.dynamic_filter),
      cleaner_(config.region_cleaning, map_) {}

void mergeAcrossCameras(std::vector<RigBox>& boxes, double gap_m) {
  const auto overlap = [gap_m](const Box3& a, const Box3& b) {
    const Vec3 d = (a.center - b.center).cwiseAbs();
    const Vec3 reach = 0.5 * (a.size + b.size) + Vec3::Constant(gap_m);
    return d.x() <= reach.x() && d.y() <= reach.y();
  };
  bool merged = true;
  while (merged) {
    merged = false;
    for (std::size_t i = 0; i < boxes.size() && !merged; ++i)
      for (std::size_t j = i + 1; j < boxes.size() && !merged; ++j) {
        RigBox& a = boxes[i];
        const RigBox& b = boxes[j];
        if (a.camera == b.camera || !overlap(a.box, b.box)) continue;
        const Vec3 lo = a.box.min().cwiseMin(b.box.min());
        const Vec3 hi = a.box.max().cwiseMax(b.box.max());
        a.box.center = 0.5 * (lo + hi);
        a.box.size = hi - lo;
        // Each camera cut off what the other saw: the union is as far from the edges as the
        // farther of the two (one wide image).
        a.cut.left = std::max(a.cut.left, b.cut.left);
        a.cut.right = std::max(a.cut.right, b.cut.right);
        a.cut.top = std::max(a.cut.top, b.cut.top);
        a.cut.bottom = std::max(a.cut.bottom, b.cut.bottom);
        a.cut.moved_in = std::max(a.cut.moved_in, b.cut.moved_in);  // either view's evidence
        a.cut.occluded_left = a.cut.occluded_left || b.cut.occluded_left;
        a.cut.occluded_right = a.cut.occluded_right || b.cut.occluded_right;
        boxes.erase(boxes.begin() + static_cast<std::ptrdiff_t>(j));
        merged = true;
      }
  }
}

bool VisionPerception::detectIn(const DepthFrame& frame, int camera, std::vector<RigBox>* out,
                                bool keep) {
  const bool map_updated = map_.integrateDepthFrame(frame);
  std::vector<RegionProposal> proposals = detector_.detect(frame);
  std::vector<FusedObstacle> fused =
      fusion_.refine(proposals, map_, &cleaner_, frame.world_T_camera.translation());
  fusion_.refineFootprints(fused, frame);
  fusion_.markOccludedSides(fused, frame);
  // The evidence is measured on the box as the voxels give it, before a side cut is completed.
  fusion_.measureMovedIn(fused, map_, frame.world_T_camera.translation(), frame.time_s);
  fusion_.completeSideCuts(fused, frame);
  for (const FusedObstacle& f : fused) {
    const RegionProposal& p = f.proposal;
    out->push_back(
        {f.box,
         {p.u_min, frame.intrinsics.width - 1 - p.u_max, p.v_min,
          frame.intrinsics.height - 1 - p.v_max, f.hit_voxels > 0 ? f.movedInFraction() : -1.0,
          f.occluded_left, f.occluded_right},
         camera});
  }
  if (keep) {
    proposals_ = std::move(proposals);
    fused_ = std::move(fused);
  }
  return map_updated;
}

// The four steps of the vision-aided 3D dynamic map, after the map update. With a rig, each
// camera's frame updates the map and is detected and fused in turn (the fusion reads the
// voxels its own frame saw); the boxes of all cameras, merged where one object spans two
// views, go to the tracker together. The dynamic regions are cleaned with the map's updates
// (the released map cleans them in its inflation, on the update's 20 Hz timer).
void VisionPerception::processFrame(const PerceptionInput& input) {
  if (input.frame == nullptr) return;
  const DepthFrame& frame = *input.frame;
  std::vector<RigBox> found;
  const bool map_updated = detectIn(frame, 0, &found, true);
  for (std::size_t i = 0; i < input.rig_frames.size(); ++i)
    detectIn(*input.rig_frames[i], static_cast<int>(i) + 1, &found, false);
  if (!input.rig_frames.empty()) mergeAcrossCameras(found, kRigMergeGapM);
  std::vector<Box3> boxes;
  std::vector<ViewCut> cuts;
  boxes.reserve(found.size());
  cuts.reserve(found.size());
  for (const RigBox& f : found) {
    boxes.push_back(f.box);
    cuts.push_back(f.cut);
  }
  tracker_.update(boxes, frame.time_s, frame.world_T_camera.translation(), &cuts);
  if (!map_updated) return;
  for (const Track& t : tracker_.tracks())
    if (t.vote.dynamic) cleaner_.cleanHistory(t.box_history, map_);
}

}  // namespace vigo
