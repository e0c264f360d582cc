#include <string>

#include "perception/null_perception.h"
#include "perception/perception_modes.h"

namespace vigo {

GroundTruthPerceptionConfig GroundTruthPerceptionConfig::fromConfig(const ConfigNode& node) {
  GroundTruthPerceptionConfig c;
  if (!node.valid()) return c;
  node.expectKeys({"view_range_m", "view_fov_rad", "clean_margin_m"});
  c.view.range_m = node.getPositive("view_range_m", c.view.range_m);
  c.view.fov_rad = node.getInRange("view_fov_rad", 0.0, 2.0 * M_PI, c.view.fov_rad);
  c.clean_margin_m = node.getNonNegative("clean_margin_m", c.clean_margin_m);
  return c;
}

PerceptionConfig PerceptionConfig::fromConfig(const ConfigNode& node) {
  node.expectKeys({"mode", "occupancy_map", "udepth_detector", "map_depth_fusion", "tracker",
                   "dynamic_filter", "region_cleaning", "ground_truth"});
  PerceptionConfig c;
  const std::string mode = node.getString("mode");
  if (mode == "vision")
    c.mode = PerceptionMode::Vision;
  else if (mode == "ground_truth")
    c.mode = PerceptionMode::GroundTruth;
  else if (mode == "map_only")
    c.mode = PerceptionMode::MapOnly;
  else
    node.at("mode").fail("unknown perception mode '" + mode +
                         "' (expected vision, ground_truth or map_only)");
  c.occupancy_map = OccupancyMapConfig::fromConfig(node.child("occupancy_map"));
  c.udepth_detector = UDepthDetectorConfig::fromConfig(node.child("udepth_detector"));
  c.map_depth_fusion = MapDepthFusionConfig::fromConfig(node.child("map_depth_fusion"));
  c.occupancy_map.record_free_times = c.map_depth_fusion.moved_in_window_s > 0.0;
  c.tracker = DynamicObstacleTrackerConfig::fromConfig(node.child("tracker"));
  c.dynamic_filter = DynamicObstacleFilterConfig::fromConfig(node.child("dynamic_filter"));
  if (c.dynamic_filter.moved_in_min_fraction > 0.0 && c.map_depth_fusion.moved_in_window_s <= 0.0)
    node.child("dynamic_filter")
        .at("moved_in_min_fraction")
        .fail("needs map_depth_fusion.moved_in_window_s > 0 (the evidence it reads)");
  // The gate compares measured boxes that the tracker keeps history_size deep.
  if (c.dynamic_filter.edge_consistency_thresh > 0.0 &&
      c.dynamic_filter.edge_consistency_frames >= c.tracker.history_size)
    node.child("dynamic_filter").fail("edge_consistency_frames must be below tracker.history_size");
  c.region_cleaning = DynamicRegionCleanerConfig::fromConfig(node.child("region_cleaning"));
  c.ground_truth = GroundTruthPerceptionConfig::fromConfig(node.child("ground_truth"));
  return c;
}

PerceptionDiagnostics::Grid mapGrid(const OccupancyMap& map) {
  return {map.voxelCenter(Index3::Zero()) - Vec3::Constant(0.5 * map.resolution()), map.dims()};
}

PerceptionDiagnostics MapOnlyPerception::diagnostics() const {
  PerceptionDiagnostics d;
  d.map_grid = mapGrid(map_);
  return d;
}

PerceptionDiagnostics GroundTruthPerception::diagnostics() const {
  PerceptionDiagnostics d;
  d.map_grid = mapGrid(map_);
  return d;
}

PerceptionDiagnostics VisionPerception::diagnostics() const {
  PerceptionDiagnostics d;
  d.map_grid = mapGrid(map_);
  for (const RegionProposal& p : proposals_)
    d.proposals.push_back({p.u_min, p.u_max, p.v_min, p.v_max, p.world_box});
  for (const FusedObstacle& f : fused_) d.fused.push_back(f.box);
  for (const Track& t : tracker_.tracks()) {
    PerceptionDiagnostics::Track k;
    k.id = t.id;
    k.age = t.age;
    k.missed = t.missed;
    k.box = t.box;
    for (int v : t.vote.votes) k.votes += v;
    k.dynamic = t.vote.dynamic;
    k.cut_by_view = t.cut_by_view;
    if (!t.measured_boxes.empty()) k.last_measured = t.measured_boxes.back();
    d.tracks.push_back(k);
  }
  return d;
}

std::unique_ptr<Perception> makePerception(const PerceptionConfig& config,
                                           const Box3& world_bounds) {
  switch (config.mode) {
    case PerceptionMode::Vision:
      return std::make_unique<VisionPerception>(config, world_bounds);
    case PerceptionMode::GroundTruth:
      return std::make_unique<GroundTruthPerception>(config, world_bounds);
    case PerceptionMode::MapOnly:
      return std::make_unique<MapOnlyPerception>(config.occupancy_map, world_bounds);
  }
  return nullptr;
}

std::unique_ptr<Perception> makePerception(const ConfigNode& perception_cfg,
                                           const Box3& world_bounds) {
  // Mode `none` reads nothing else (it has no parameters).
  if (perception_cfg.getString("mode") == "none") return makeNullPerception(world_bounds);
  return makePerception(PerceptionConfig::fromConfig(perception_cfg), world_bounds);
}

}  // namespace vigo
