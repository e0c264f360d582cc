// Where the camera has looked (planning/view_history.h) and the heading that looks where an
// unseen walker could come from (vigo_plus's threat_look_deg).
#include <gtest/gtest.h>

#include <cmath>

#include "grid_map.h"
#include "planning/bspline.h"
#include "planning/view_history.h"

namespace vigo {
namespace {

using testing::GridMap;

constexpr double kDeg = M_PI / 180.0;
constexpr double kHalfAngle = 39.64 * kDeg;  // the D435i at 640 px and fx 386.2

// A corridor side: open floor, with a wall along y = wall_y (0.2 m thick) when given.
GridMap floorWithWall(std::optional<double> wall_y) {
  GridMap map(Vec3(-5, -8, 0), Vec3(25, 16, 3), 0.1, 0.3);
  if (wall_y) map.addBox(Box3{Vec3(7.5, *wall_y, 1.25), Vec3(25.0, 0.2, 2.5)});
  return map;
}

// A straight trajectory from the origin along +x at 1.5 m/s, 1 m up.
BsplineTrajectory straightAlongX() {
  std::vector<Vec3> samples;
  for (int k = 0; k <= 30; ++k) samples.emplace_back(0.3 * k, 0.0, 1.0);
  BsplineBoundary boundary;
  boundary.start_velocity = Vec3(1.5, 0.0, 0.0);
  boundary.end_velocity = Vec3(1.5, 0.0, 0.0);
  return BsplineTrajectory(*BsplineTrajectory::fit(samples, 0.2, boundary), 0.2);
}

ThreatLookParams params30() {
  ThreatLookParams p;
  p.max_offset_rad = 30.0 * kDeg;
  p.half_angle_rad = kHalfAngle;
  return p;
}

TEST(ViewHistory, MarksTheViewUpToTheFirstWall) {
  const GridMap map = floorWithWall(2.0);
  ViewHistory history;
  EXPECT_TRUE(history.empty());
  history.mark(map, Vec3(0, 0, 1), 0.0, kHalfAngle, 3.0);
  EXPECT_DOUBLE_EQ(history.age(Vec2(3.0, 0.0), 4.0), 1.0);  // straight ahead, 3 m
  EXPECT_DOUBLE_EQ(history.age(Vec2(4.0, 1.5), 3.0), 0.0);  // inside the view, before the wall
  // Behind the wall, behind the camera, and beyond the view's side: never seen.
  EXPECT_TRUE(std::isinf(history.age(Vec2(4.0, 2.6), 3.0)));
  EXPECT_TRUE(std::isinf(history.age(Vec2(-2.0, 0.0), 3.0)));
  EXPECT_TRUE(std::isinf(history.age(Vec2(1.0, -2.0), 3.0)));  // 63 deg to the right
  EXPECT_TRUE(std::isinf(history.age(Vec2(ViewHistory::kRangeM + 0.5, 0.0), 3.0)));
  history.clear();
  EXPECT_TRUE(std::isinf(history.age(Vec2(3.0, 0.0), 3.0)));
}

// A wall 1 m to the right of the way leaves little ground there a person could come from;
// with nothing seen yet the heading turns toward the open left, and once the left has just
// been looked at, it no longer does.
TEST(ThreatLook, TurnsTowardTheOpenSideItHasNotSeen) {
  const GridMap map = floorWithWall(-1.0);
  const BsplineTrajectory traj = straightAlongX();
  ViewHistory history;
  const double fresh = threatOffset(history, map, traj, 1.0, 0.0, params30());
  EXPECT_GT(fresh, 10.0 * kDeg);
  EXPECT_LE(fresh, 30.0 * kDeg + 1e-12);
  history.mark(map, Vec3(0, 0, 1), fresh, kHalfAngle, 1.0);
  EXPECT_LE(threatOffset(history, map, traj, 1.0, 0.0, params30()), 0.0);
  // Long after that look the left is stale again.
  EXPECT_GT(threatOffset(history, map, traj, 10.0, 0.0, params30()), 10.0 * kDeg);
}

// With walls on both sides at the same distance and nothing seen, no side is worth a turn;
// without a view to look with (half angle 0) or a turn allowed (0 deg), the offset is 0.
TEST(ThreatLook, NoTurnWithoutASideToPrefer) {
  GridMap map = floorWithWall(-1.0);
  map.addBox(Box3{Vec3(7.5, 1.0, 1.25), Vec3(25.0, 0.2, 2.5)});
  const BsplineTrajectory traj = straightAlongX();
  const ViewHistory history;
  EXPECT_DOUBLE_EQ(threatOffset(history, map, traj, 1.0, 0.0, params30()), 0.0);
  ThreatLookParams blind = params30();
  blind.half_angle_rad = 0.0;
  EXPECT_DOUBLE_EQ(threatOffset(history, floorWithWall(-1.0), traj, 1.0, 0.0, blind), 0.0);
  ThreatLookParams fixed = params30();
  fixed.max_offset_rad = 0.0;
  EXPECT_DOUBLE_EQ(threatOffset(history, floorWithWall(-1.0), traj, 1.0, 0.0, fixed), 0.0);
}

}  // namespace
}  // namespace vigo
