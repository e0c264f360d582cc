#include "planning/planning_problem.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace vigo {

MapSnapshot::MapSnapshot(const Vec3& origin, double resolution, const Eigen::Vector3i& dims,
                         std::vector<std::uint8_t> flags)
    : origin_(origin), res_(resolution), dims_(dims), flags_(std::move(flags)) {
  const std::size_t n = static_cast<std::size_t>(dims.x()) * dims.y() * dims.z();
  if (!(resolution > 0.0) || dims.minCoeff() <= 0 || flags_.size() != n)
    throw std::invalid_argument("map snapshot: grid size and flag count disagree");
}

// The same quantisation as OccupancyMap::toIndex, so that answers match voxel for voxel.
int MapSnapshot::flagsAt(const Vec3& p) const {
  int idx[3];
  for (int k = 0; k < 3; ++k) {
    const double g = (p[k] - origin_[k]) / res_;
    if (!(g >= 0.0) || g >= dims_[k]) return -1;
    idx[k] = static_cast<int>(g);
  }
  return flags_[(static_cast<std::size_t>(idx[2]) * dims_.y() + idx[1]) * dims_.x() + idx[0]];
}

bool MapSnapshot::isInflatedOccupied(const Vec3& p) const {
  const int f = flagsAt(p);
  return f < 0 || (f & kInflated) != 0;
}

bool MapSnapshot::isOccupied(const Vec3& p) const {
  const int f = flagsAt(p);
  return f < 0 || (f & kOccupied) != 0;
}

bool MapSnapshot::isUnknown(const Vec3& p) const {
  const int f = flagsAt(p);
  return f >= 0 && (f & kUnknown) != 0;
}

bool MapSnapshot::isInflatedOccupiedLine(const Vec3& a, const Vec3& b) const {
  // The first and the last sample of the loop below: when either lies outside the grid the
  // answer is known, and otherwise the segment is short enough to count its samples in an int
  // (a recorded problem may hold any finite coordinates).
  if (MapSnapshot::isInflatedOccupied(a) || MapSnapshot::isInflatedOccupied(a + (b - a) * 1.0))
    return true;
  const double len = (b - a).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(len / res_)));
  for (int i = 0; i <= n; ++i) {
    if (MapSnapshot::isInflatedOccupied(a + (b - a) * (static_cast<double>(i) / n))) return true;
  }
  return false;
}

MapSnapshot snapshotMap(const StaticMapView& view, const Vec3& origin,
                        const Eigen::Vector3i& dims) {
  std::vector<std::uint8_t> flags(static_cast<std::size_t>(dims.x()) * dims.y() * dims.z(), 0);
  std::size_t k = 0;
  const double res = view.resolution();
  for (int z = 0; z < dims.z(); ++z)
    for (int y = 0; y < dims.y(); ++y)
      for (int x = 0; x < dims.x(); ++x, ++k) {
        const Vec3 c = origin + (Vec3(x, y, z) + Vec3::Constant(0.5)) * res;
        std::uint8_t f = 0;
        if (view.isOccupied(c)) f |= MapSnapshot::kOccupied;
        if (view.isInflatedOccupied(c)) f |= MapSnapshot::kInflated;
        if (view.isUnknown(c)) f |= MapSnapshot::kUnknown;
        flags[k] = f;
      }
  return MapSnapshot(origin, res, dims, std::move(flags));
}

}  // namespace vigo
