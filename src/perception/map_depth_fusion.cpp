#include "perception/map_depth_fusion.h"

#include <algorithm>

namespace vigo {

MapDepthFusionConfig MapDepthFusionConfig::fromConfig(const ConfigNode& node) {
  MapDepthFusionConfig c;
  if (!node.valid()) return c;
  node.expectKeys({"raw_box_width_limit_upper_m", "raw_box_height_limit_upper_m", "raw_box_height_clamp_m",
                   "inflate_coefficient", "map_refine_floor_m", "square_footprint", "voxels"});
  c.raw_box_width_limit_upper_m = node.getPositive("raw_box_width_limit_upper_m", c.raw_box_width_limit_upper_m);
  c.raw_box_height_limit_upper_m = node.getPositive("raw_box_height_limit_upper_m", c.raw_box_height_limit_upper_m);
  c.raw_box_height_clamp_m = node.getPositive("raw_box_height_clamp_m", c.raw_box_height_clamp_m);
  c.inflate_coefficient = node.getInRange("inflate_coefficient", 0.1, 10.0, c.inflate_coefficient);
  c.map_refine_floor_m = node.getDouble("map_refine_floor_m", c.map_refine_floor_m);
  if (node.has("square_footprint")) {
    const std::string s = node.getString("square_footprint");
    if (s == "max") c.square_footprint_max = true;
    else if (s == "mean") c.square_footprint_max = false;
    else node.at("square_footprint").fail("expected 'mean' or 'max', got '" + s + "'");
  }
  if (node.has("voxels")) {
    const std::string s = node.getString("voxels");
    if (s == "observed") c.observed_voxels_only = true;
    else if (s == "map") c.observed_voxels_only = false;
    else node.at("voxels").fail("expected 'map' or 'observed', got '" + s + "'");
  }
  return c;
}

std::vector<FusedObstacle> MapDepthFusion::refine(const std::vector<RegionProposal>& proposals,
                                                  const OccupancyMap& map, const DynamicRegionCleaner* cleaner,
                                                  const Vec3& camera_position) const {
  std::vector<FusedObstacle> out;
  const double half_res = 0.5 * map.resolution();
  for (const RegionProposal& p : proposals) {
    Box3 raw = p.world_box;
    // Large planar structures (walls) are never people: drop them before touching the map.
    if (raw.size.x() > cfg_.raw_box_width_limit_upper_m && raw.size.y() > cfg_.raw_box_width_limit_upper_m)
      continue;
    if (raw.size.z() > cfg_.raw_box_height_limit_upper_m) raw.size.z() = cfg_.raw_box_height_clamp_m;

    // Paper: the proposal is enlarged by the inflating factor (per axis). The released code
    // searched a square of side max(width) instead, which lets the proposal of a wall facing
    // the camera take in every obstacle standing in front of it.
    const Vec3 half = 0.5 * cfg_.inflate_coefficient * raw.size;
    const Vec3 search_min(raw.center.x() - half.x(), raw.center.y() - half.y(), cfg_.map_refine_floor_m);
    const Vec3 search_max(raw.center.x() + half.x(), raw.center.y() + half.y(), raw.center.z() + half.z());
    Index3 lo, hi;
    if (!map.indexRange(search_min, search_max, lo, hi)) continue;

    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    bool found = false;
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int x = lo.x(); x <= hi.x(); ++x) {
          const Index3 g(x, y, z);
          const int li = map.linear(g);
          if (cfg_.observed_voxels_only && !map.hitInLastFrame(li)) continue;
          if (!map.isOccupiedAt(li) && !(cleaner != nullptr && cleaner->wasCleaned(li))) continue;
          const Vec3 c = map.voxelCenter(g);
          x0 = std::min(x0, c.x() - half_res);
          x1 = std::max(x1, c.x() + half_res);
          y0 = std::min(y0, c.y() - half_res);
          y1 = std::max(y1, c.y() + half_res);
          found = true;
        }
    if (!found) continue;

    FusedObstacle f;
    f.proposal = p;
    const double wx = x1 - x0, wy = y1 - y0;
    if (cfg_.square_footprint_max) {
      // The unseen part of an object lies behind its visible surface: grow the shorter side
      // away from the camera, so the centre does not move as other faces come into view.
      const double w = std::max(wx, wy);
      if (camera_position.x() <= 0.5 * (x0 + x1)) x1 = x0 + w;
      else x0 = x1 - w;
      if (camera_position.y() <= 0.5 * (y0 + y1)) y1 = y0 + w;
      else y0 = y1 - w;
      f.box.center = Vec3(0.5 * (x0 + x1), 0.5 * (y0 + y1), raw.center.z());
      f.box.size = Vec3(w, w, raw.size.z());
    } else {
      const double w = 0.5 * (wx + wy);
      f.box.center = Vec3(0.5 * (x0 + x1), 0.5 * (y0 + y1), raw.center.z());
      f.box.size = Vec3(w, w, raw.size.z());
    }
    out.push_back(f);
  }
  return out;
}

}  // namespace vigo
