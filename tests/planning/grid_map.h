// A synthetic static map for planner tests and benchmarks: boxes and vertical cylinders
// rasterised into a voxel grid, with inflation by a fixed margin, behind StaticMapView.
// Queries are array look-ups, like perception's occupancy map.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/map_view.h"
#include "core/types.h"

namespace vigo::testing {

class GridMap : public StaticMapView {
 public:
  // The map covers [origin, origin + extent); outside counts as occupied.
  GridMap(const Vec3& origin, const Vec3& extent, double resolution, double inflation_m)
      : origin_(origin), res_(resolution), inflation_(inflation_m) {
    for (int d = 0; d < 3; ++d)
      dims_[d] = std::max(1, static_cast<int>(std::ceil(extent[d] / res_)));
    occupied_.assign(static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2], 0);
    inflated_ = occupied_;
  }

  void addBox(const Box3& box) {
    boxes_.push_back(box);
    rasterise(
        box.min() - Vec3::Constant(inflation_), box.max() + Vec3::Constant(inflation_),
        [&](const Vec3& p) { return box.contains(p); },
        [&](const Vec3& p) {
          return ((p - box.center).cwiseAbs().array() <= (0.5 * box.size.array() + inflation_))
              .all();
        });
  }

  // Vertical cylinder of radius r between z0 and z1.
  void addCylinder(const Vec2& c, double r, double z0, double z1) {
    const Vec3 lo(c.x() - r - inflation_, c.y() - r - inflation_, z0 - inflation_);
    const Vec3 hi(c.x() + r + inflation_, c.y() + r + inflation_, z1 + inflation_);
    rasterise(
        lo, hi,
        [&](const Vec3& p) { return (p.head<2>() - c).norm() <= r && p.z() >= z0 && p.z() <= z1; },
        [&](const Vec3& p) {
          return (p.head<2>() - c).norm() <= r + inflation_ && p.z() >= z0 - inflation_ &&
                 p.z() <= z1 + inflation_;
        });
  }

  double resolution() const override { return res_; }
  bool isInflatedOccupied(const Vec3& p) const override {
    const long i = index(p);
    return i < 0 || inflated_[static_cast<std::size_t>(i)] != 0;
  }
  bool isOccupied(const Vec3& p) const override {
    const long i = index(p);
    return i < 0 || occupied_[static_cast<std::size_t>(i)] != 0;
  }
  bool isUnknown(const Vec3&) const override { return false; }
  double inflation() const { return inflation_; }

 private:
  long index(const Vec3& p) const {
    int c[3];
    for (int d = 0; d < 3; ++d) {
      c[d] = static_cast<int>(std::floor((p[d] - origin_[d]) / res_));
      if (c[d] < 0 || c[d] >= dims_[d]) return -1;
    }
    return (static_cast<long>(c[2]) * dims_[1] + c[1]) * dims_[0] + c[0];
  }

  template <typename Occ, typename Inf>
  void rasterise(const Vec3& lo, const Vec3& hi, Occ occ, Inf inf) {
    int a[3], b[3];
    for (int d = 0; d < 3; ++d) {
      a[d] = std::clamp(static_cast<int>(std::floor((lo[d] - origin_[d]) / res_)) - 1, 0,
                        dims_[d] - 1);
      b[d] = std::clamp(static_cast<int>(std::floor((hi[d] - origin_[d]) / res_)) + 1, 0,
                        dims_[d] - 1);
    }
    for (int z = a[2]; z <= b[2]; ++z)
      for (int y = a[1]; y <= b[1]; ++y)
        for (int x = a[0]; x <= b[0]; ++x) {
          const Vec3 p = origin_ + res_ * Vec3(x + 0.5, y + 0.5, z + 0.5);
          const std::size_t i = (static_cast<std::size_t>(z) * dims_[1] + y) * dims_[0] + x;
          if (occ(p)) occupied_[i] = 1;
          if (inf(p)) inflated_[i] = 1;
        }
  }

  Vec3 origin_;
  double res_;
  double inflation_;
  int dims_[3]{1, 1, 1};
  std::vector<unsigned char> occupied_;
  std::vector<unsigned char> inflated_;
  std::vector<Box3> boxes_;
};

}  // namespace vigo::testing
