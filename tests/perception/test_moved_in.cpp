// The moved-in evidence: the map's last free times, the fusion's fraction of a box's voxels
// that the camera saw empty a moment ago, and the filter's relief that reads it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "perception/dynamic_obstacle_filter.h"
#include "perception/map_depth_fusion.h"
#include "perception/occupancy_map.h"
#include "test_support.h"

namespace vigo {
namespace {

using test::makeBox;

constexpr float kNever = -std::numeric_limits<float>::infinity();

OccupancyMapConfig recordingConfig() {
  OccupancyMapConfig c = test::plusPerceptionStruct().occupancy_map;
  c.record_free_times = true;
  return c;
}

// A still camera at x = 2 (1.55 m up) looking along +x at a wall at x = 5.05.
struct Scene {
  explicit Scene(const OccupancyMapConfig& c = recordingConfig()) : map(c, test::testWorld()) {}
  OccupancyMap map;
  Iso3 pose = test::levelCameraPose(Vec3(2.0, 0.0, 1.55), 0.0);
  Box3 wall = makeBox(Vec3(5.05, -6, 0), Vec3(5.5, 6, 3));
  // Frames at 30 Hz from t0 on; returns the time of the last one.
  double frames(const std::vector<Box3>& boxes, double t0, int n) {
    double t = t0;
    for (int i = 0; i < n; ++i) {
      t = t0 + i / 30.0;
      map.integrateDepthFrame(test::renderDepth(boxes, pose, t));
    }
    return t;
  }
  int at(const Vec3& p) const {
    Index3 i;
    EXPECT_TRUE(map.toIndex(p, i));
    return map.linear(i);
  }
};

TEST(MovedIn, TheMapRecordsWhenARayLastLeftAVoxelFree) {
  Scene s;
  const double t = s.frames({s.wall}, 0.0, 3);
  const int in_front = s.at(Vec3(4.05, 0.0, 1.55)), wall = s.at(Vec3(5.05, 0.0, 1.55));
  EXPECT_EQ(s.map.lastFreeTime(in_front), static_cast<float>(t));
  EXPECT_EQ(s.map.lastFreeTime(wall), kNever);  // rays end at the wall: never free
  // A person steps into the free space: its voxels are hit and keep the time they were free.
  const Box3 person = makeBox(Vec3(4.0, -0.25, 0.0), Vec3(4.5, 0.25, 1.8));
  s.frames({s.wall, person}, 0.5, 2);
  EXPECT_EQ(s.map.lastFreeTime(in_front), static_cast<float>(t));
  EXPECT_TRUE(s.map.hitInLastFrame(in_front));
  // Off (every shipped method but the key's): nothing recorded.
  Scene off(test::plusPerceptionStruct().occupancy_map);
  off.frames({off.wall}, 0.0, 3);
  EXPECT_EQ(off.map.lastFreeTime(off.at(Vec3(4.05, 0.0, 1.55))), kNever);
}

FusedObstacle fusedBox(const Box3& b) {
  FusedObstacle f;
  f.box = b;
  return f;
}

MapDepthFusionConfig movedInFusion(double window_s) {
  MapDepthFusionConfig c = test::plusPerceptionStruct().map_depth_fusion;
  c.moved_in_window_s = window_s;
  return c;
}

TEST(MovedIn, APersonWhereTheCameraSawFreeSpaceHasMovedInAndAWallHasNot) {
  Scene s;
  s.frames({s.wall}, 0.0, 10);
  const Box3 person = makeBox(Vec3(4.0, -0.25, 0.0), Vec3(4.5, 0.25, 1.8));
  const double t = s.frames({s.wall, person}, 0.4, 1);
  const Vec3 camera = s.pose.translation();
  std::vector<FusedObstacle> fused{fusedBox(person),
                                   fusedBox(makeBox(Vec3(5.0, 0.5, 0.2), Vec3(5.2, 1.0, 2.0)))};
  MapDepthFusion(movedInFusion(1.0)).measureMovedIn(fused, s.map, camera, t);
  ASSERT_GT(fused[0].hit_voxels, 20);
  EXPECT_GT(fused[0].movedInFraction(), 0.9);
  ASSERT_GT(fused[1].hit_voxels, 20);      // the wall's piece is seen ...
  EXPECT_EQ(fused[1].moved_in_voxels, 0);  // ... but never stood in free space
  // A window shorter than the time since the space was last seen free (0.1 s): no evidence.
  MapDepthFusion(movedInFusion(0.05)).measureMovedIn(fused, s.map, camera, t);
  EXPECT_EQ(fused[0].moved_in_voxels, 0);
  // Beyond moved_in_max_range_m (the depth noise's range) nothing is measured.
  MapDepthFusionConfig near = movedInFusion(1.0);
  near.moved_in_max_range_m = 1.5;
  MapDepthFusion(near).measureMovedIn(fused, s.map, camera, t);
  EXPECT_EQ(fused[0].hit_voxels, 0);
  EXPECT_EQ(fused[0].movedInFraction(), 0.0);
}

TEST(MovedIn, APersonWhoStaysLosesTheEvidenceAfterTheWindow) {
  Scene s;
  s.frames({s.wall}, 0.0, 10);
  const Box3 person = makeBox(Vec3(4.0, -0.25, 0.0), Vec3(4.5, 0.25, 1.8));
  const double t = s.frames({s.wall, person}, 0.4, 45);  // 1.5 s standing
  std::vector<FusedObstacle> fused{fusedBox(person)};
  MapDepthFusion(movedInFusion(1.0)).measureMovedIn(fused, s.map, s.pose.translation(), t);
  ASSERT_GT(fused[0].hit_voxels, 20);
  EXPECT_LT(fused[0].movedInFraction(), 0.1);
}

DynamicObstacleFilterConfig movedInFilter(DynamicObstacleFilterConfig::MovedInRelief relief) {
  DynamicObstacleFilterConfig c = test::plusPerceptionStruct().dynamic_filter;
  c.view_cut_sides = false;
  c.moved_in_min_fraction = 0.5;
  c.moved_in_relief = relief;
  return c;
}

// The sliver of a person walking in from beyond the image's left side: 0.15 m wide.
TEST(MovedIn, ASliverAtTheSidePassesTheShapeTestOnlyWithTheEvidence) {
  const DynamicObstacleFilter f(movedInFilter(DynamicObstacleFilterConfig::MovedInRelief::Sides));
  const Box3 sliver = test::personBox(3.0, 1.0, Vec3(0.15, 0.15, 1.7));
  ViewCut cut;
  cut.left = 0;
  cut.moved_in = 0.9;
  EXPECT_TRUE(f.isPersonShaped(sliver, cut));
  cut.moved_in = 0.2;  // a wall's end sliding along the side: it never stood in free space
  EXPECT_FALSE(f.isPersonShaped(sliver, cut));
  cut.moved_in = -1.0;  // not measured
  EXPECT_FALSE(f.isPersonShaped(sliver, cut));
  ViewCut inside;  // not cut: the widths take the whole test, evidence or not
  inside.moved_in = 0.9;
  EXPECT_FALSE(f.isPersonShaped(sliver, inside));
  // Off: the released test.
  DynamicObstacleFilterConfig off =
      movedInFilter(DynamicObstacleFilterConfig::MovedInRelief::Sides);
  off.moved_in_min_fraction = 0.0;
  cut.moved_in = 0.9;
  EXPECT_FALSE(DynamicObstacleFilter(off).isPersonShaped(sliver, cut));
}

TEST(MovedIn, WithTheShapeReliefAMovingBoxThatMovedInVotesMovingWhateverItsShape) {
  const DynamicObstacleFilter f(movedInFilter(DynamicObstacleFilterConfig::MovedInRelief::Shape));
  const Box3 cart = test::personBox(3.0, 1.0, Vec3(0.8, 0.6, 0.9));  // not person-shaped
  ASSERT_FALSE(f.isPersonShaped(cart));
  const std::deque<Vec2> centers{Vec2(3.0, 1.0), Vec2(3.05, 1.0)};
  ViewCut cut;
  cut.moved_in = 0.8;
  DynamicVoteState moved;
  f.classify(1.0, centers, cart, moved, nullptr, cut);
  EXPECT_EQ(moved.votes.back(), 1);
  cut.moved_in = 0.3;
  DynamicVoteState stayed;
  f.classify(1.0, centers, cart, stayed, nullptr, cut);
  EXPECT_EQ(stayed.votes.back(), 0);
}

}  // namespace
}  // namespace vigo
