// A* on the inflated occupancy of a StaticMapView (26-connected, step = map resolution) and
// line-of-sight shortcutting. Used by the guide-point assigner to find the detour around a
// run of colliding control points. The search is bounded by a node count, an iteration
// count and a box around the two end points; there is no wall-clock limit, so the result is
// the same on every machine.
#pragma once

#include <string>
#include <vector>

#include "core/config.h"
#include "core/map_view.h"
#include "core/types.h"

namespace vigo {

struct AstarConfig {
  int max_nodes{20000};         // nodes created before giving up
  int max_iterations{20000};    // node expansions before giving up
  double search_margin_m{3.0};  // the search box is the end points' bounding box plus this
  // Keep the search in the horizontal plane of the start (the 26-neighbourhood without
  // vertical moves); used when the trajectory is planned planar.
  bool planar{true};
  double min_height_m{0.3};  // bounds of the search in z when not planar
  double max_height_m{2.5};
  static AstarConfig fromConfig(const ConfigNode& node);
};

struct AstarResult {
  bool ok{false};
  std::vector<Vec3> path;  // start ... goal (exact end points), empty on failure
  std::string failure;     // why it failed
  int iterations{0};
  int nodes{0};
};

class OccupancyAstar {
 public:
  explicit OccupancyAstar(const AstarConfig& config) : config_(config) {}
  // Path from start to goal through inflated-free space. The end points themselves may be
  // occupied only if they are the nodes the search starts from / ends at.
  AstarResult search(const Vec3& start, const Vec3& goal, const StaticMapView& map) const;

 private:
  AstarConfig config_;
};

// A map view that adds a horizontal clearance to the inflated occupancy: a point counts as
// inflated-occupied when the base map is inflated-occupied at it or at one of 8 points
// `clearance` away around it in the horizontal plane. A path searched and shortcut on it keeps
// about that much room from the inflated obstacles, so that the B-spline fitted to it does
// not cut into them at the corners.
class ClearanceMapView : public StaticMapView {
 public:
  ClearanceMapView(const StaticMapView& base, double clearance_m)
      : base_(base), clearance_(clearance_m) {}
  double resolution() const override { return base_.resolution(); }
  bool isInflatedOccupied(const Vec3& p) const override;
  bool isOccupied(const Vec3& p) const override { return base_.isOccupied(p); }
  bool isUnknown(const Vec3& p) const override { return base_.isUnknown(p); }

 private:
  const StaticMapView& base_;
  double clearance_;
};

// Greedy line-of-sight shortcut of a path on the inflated map: keeps the first point, then
// always the farthest following point that is still visible from the last kept one.
std::vector<Vec3> shortcutPath(const std::vector<Vec3>& path, const StaticMapView& map);

}  // namespace vigo
