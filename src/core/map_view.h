// The read-only view of the static map that planners query. Perception's occupancy map
// implements it; planner tests implement it with synthetic geometry.
#pragma once

#include <algorithm>
#include <cmath>

#include "core/types.h"

namespace vigo {

class StaticMapView {
 public:
  virtual ~StaticMapView() = default;
  // Voxel edge length (m); planners search and sample at this step.
  virtual double resolution() const = 0;
  // Occupied after inflation by the robot size. Outside the map counts as occupied.
  // Unknown space counts as free.
  virtual bool isInflatedOccupied(const Vec3& p) const = 0;
  // Occupied without inflation.
  virtual bool isOccupied(const Vec3& p) const = 0;
  // Never observed.
  virtual bool isUnknown(const Vec3& p) const = 0;
  // True if any sample along the segment (at map resolution) is inflated-occupied.
  virtual bool isInflatedOccupiedLine(const Vec3& a, const Vec3& b) const;
};

inline bool StaticMapView::isInflatedOccupiedLine(const Vec3& a, const Vec3& b) const {
  const double len = (b - a).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(len / resolution())));
  for (int i = 0; i <= n; ++i) {
    if (isInflatedOccupied(a + (b - a) * (static_cast<double>(i) / n))) return true;
  }
  return false;
}

}  // namespace vigo
