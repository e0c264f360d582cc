#include "perception/dynamic_region_cleaner.h"

#include <algorithm>

namespace vigo {

DynamicRegionCleanerConfig DynamicRegionCleanerConfig::fromConfig(const ConfigNode& node) {
  DynamicRegionCleanerConfig c;
  if (!node.valid()) return c;
  node.expectKeys(
      {"history_size", "history_skip", "inflate_coefficient", "extra_height_m", "min_step_m"});
  c.history_size = node.getIntInRange("history_size", 1, 100000, c.history_size);
  c.history_skip = node.getIntInRange("history_skip", 1, 1000, c.history_skip);
  c.inflate_coefficient = node.getInRange("inflate_coefficient", 0.1, 10.0, c.inflate_coefficient);
  c.extra_height_m = node.getNonNegative("extra_height_m", c.extra_height_m);
  c.min_step_m = node.getNonNegative("min_step_m", c.min_step_m);
  return c;
}

DynamicRegionCleaner::DynamicRegionCleaner(const DynamicRegionCleanerConfig& config,
                                           const OccupancyMap& map)
    : cfg_(config),
      cleaned_(static_cast<std::size_t>(map.dims().x()) * map.dims().y() * map.dims().z(), 0) {}

int DynamicRegionCleaner::cleanRegion(const Box3& region, OccupancyMap& map) {
  Index3 lo, hi;
  if (!map.indexRange(region.min(), region.max(), lo, hi)) return 0;
  int freed = 0;
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const int li = map.linear(Index3(x, y, z));
        if (map.clearVoxel(li)) {
          cleaned_[li] = 1;
          ++freed;
        }
      }
  return freed;
}

int DynamicRegionCleaner::cleanHistory(const std::deque<Box3>& history, OccupancyMap& map) {
  int freed = 0;
  const int n = static_cast<int>(history.size());
  const int first = std::max(0, n - cfg_.history_size);
  bool have_last = false;
  Vec3 last = Vec3::Zero();
  for (int i = n - 1; i >= first; i -= cfg_.history_skip) {
    const Box3& b = history[i];
    if (have_last && (b.center - last).norm() < cfg_.min_step_m) continue;
    have_last = true;
    last = b.center;
    Box3 region = b;
    region.size = b.size * cfg_.inflate_coefficient;
    region.size.z() += 2.0 * cfg_.extra_height_m;
    freed += cleanRegion(region, map);
  }
  return freed;
}

}  // namespace vigo
