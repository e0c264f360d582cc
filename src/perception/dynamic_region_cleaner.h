// Dynamic region cleaning (paper Sec. III-A, last step): the static occupancy map still holds
// voxels that moving obstacles occupied; the histories of confirmed dynamic obstacles tell
// where they were, and those voxels are set free.
#pragma once

#include <cstdint>
#include <deque>
#include <vector>

#include "core/config.h"
#include "core/types.h"
#include "perception/occupancy_map.h"

namespace vigo {

// Defaults from the ICRA-era dynamic map (reference notes, section 3.2).
struct DynamicRegionCleanerConfig {
  int history_size{50};  // past boxes per track that are cleaned (pre_history_clean_size)
  int history_skip{1};   // use every n-th past box (hist_clean_skip)
  double inflate_coefficient{1.15};  // past box scaled by this in x, y, z
  double extra_height_m{0.2};        // then extended up and down (clean_extra_dist)
  double min_step_m{0.1};  // skip a past box whose centre is this close to the last cleaned one

  static DynamicRegionCleanerConfig fromConfig(const ConfigNode& node);
};

class DynamicRegionCleaner {
 public:
  DynamicRegionCleaner(const DynamicRegionCleanerConfig& config, const OccupancyMap& map);

  // Free every occupied voxel whose centre is inside `region`; returns how many were freed.
  int cleanRegion(const Box3& region, OccupancyMap& map);
  // Clean along one dynamic obstacle's box history (oldest first).
  int cleanHistory(const std::deque<Box3>& history, OccupancyMap& map);

  // Map-depth fusion also accepts voxels cleaned earlier, so an obstacle whose voxels were
  // erased is still found in the map.
  bool wasCleaned(int linear_index) const { return cleaned_[linear_index] != 0; }
  const DynamicRegionCleanerConfig& config() const { return cfg_; }

 private:
  DynamicRegionCleanerConfig cfg_;
  std::vector<std::uint8_t> cleaned_;  // one flag per map voxel
};

}  // namespace vigo
