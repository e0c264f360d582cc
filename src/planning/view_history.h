// Where the camera has looked, and when (ours, for vigo_plus's `threat_look_deg`).
//
// A person the drone has not seen can only be where the camera has not looked for a while.
// ViewHistory keeps, for the ground around the drone (square cells of kCellM), the last time
// each cell was in a camera's view: out to kRangeM along rays kRayStepDeg apart, each stopped
// at the first occupied voxel of the map at the drone's height (the view does not see through
// walls). threatOffset() then picks the heading that points the view at most of the ground
// from which an unseen walker could reach the drone's coming path: the cells within
// walk_speed x tau of the trajectory's position tau ahead (tau up to horizon_s), weighted by
// how long ago the view last covered them (full weight from horizon_s ago, or never).
// A wall beside the way leaves no ground behind it; a side the view just swept is light; so
// the heading turns toward the open, stale side, and back when the other side goes stale.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "core/map_view.h"
#include "core/types.h"
#include "planning/bspline.h"

namespace vigo {

class ViewHistory {
 public:
  static constexpr double kCellM = 0.25;
  static constexpr double kRangeM = 6.0;
  static constexpr double kRayStepDeg = 2.0;

  void clear() { seen_s_.clear(); }
  bool empty() const { return seen_s_.empty(); }
  // One camera's view at time_s: from `eye` (its height is the height the walls are looked up
  // at) toward the horizontal heading `yaw` (rad), +-half_angle (rad).
  void mark(const StaticMapView& map, const Vec3& eye, double yaw, double half_angle,
            double time_s);
  // Seconds since the cell holding q was last in view at time now (infinity: never).
  double age(const Vec2& q, double now) const;

 private:
  static std::int64_t key(const Vec2& q);
  std::unordered_map<std::int64_t, double> seen_s_;  // cell -> last time in view
};

struct ThreatLookParams {
  double max_offset_rad{0.0};  // the heading turns at most this far from the way
  double half_angle_rad{0.0};  // the camera's horizontal half angle
  double walk_speed_mps{1.5};  // how fast an unseen person may walk
  double horizon_s{2.0};       // how far ahead along the trajectory threats are looked for
  // The turn must cover at least this much more weight than the way itself (hysteresis
  // against turning for a few cells).
  double min_gain{0.1};
};

// The heading offset (rad, in [-max_offset, max_offset], 5 deg steps) from `way` (the travel
// direction at the trajectory's start) whose view from the trajectory's start covers the most
// threat weight (ViewHistory above), 0 when no offset covers min_gain more than 0 does; ties go
// to the smaller turn, then to the left. Pure: the same inputs give the same offset.
double threatOffset(const ViewHistory& history, const StaticMapView& map,
                    const BsplineTrajectory& traj, double now, double way,
                    const ThreatLookParams& params);

}  // namespace vigo
