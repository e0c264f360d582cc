#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "perception/occupancy_map.h"
#include "test_support.h"

namespace vigo {
namespace {

using test::makeBox;

// Camera at x = 2 looking along +x at a wall whose face is at x = 5.05 (the middle of the
// voxel [5.0, 5.1)).
OccupancyMapConfig exactRaycastConfig() {
  OccupancyMapConfig c = test::shippedPerceptionStruct().occupancy_map;
  c.raycast_stop_traversals = 0;  // trace every ray to the camera: the exact free space
  return c;
}

struct WallScene {
  explicit WallScene(const OccupancyMapConfig& c = exactRaycastConfig())
      : map(c, test::testWorld()) {}
  OccupancyMap map;
  Iso3 pose = test::levelCameraPose(Vec3(2.0, 0.0, 1.55), 0.0);
  std::vector<Box3> boxes{makeBox(Vec3(5.05, -6, 0), Vec3(5.5, 6, 3))};
  void frames(int n) {
    const DepthFrame f = test::renderDepth(boxes, pose, 0.0);
    for (int i = 0; i < n; ++i) map.integrateDepthFrame(f);
  }
};

TEST(OccupancyMap, WallFillsExactlyItsVoxelsAndClearsTheSpaceInFront) {
  WallScene s;
  s.frames(5);
  // In the middle of the view the wall layer is occupied, everything in front free, behind unknown.
  for (double y = -1.0; y <= 1.0; y += 0.5) {
    for (double z = 1.05; z <= 2.05; z += 0.5) {
      EXPECT_TRUE(s.map.isOccupied(Vec3(5.05, y, z))) << y << " " << z;
      EXPECT_FALSE(s.map.isOccupied(Vec3(4.95, y, z))) << y << " " << z;
      EXPECT_TRUE(s.map.isUnknown(Vec3(5.15, y, z))) << y << " " << z;
      // Voxels in front of the wall and well inside the view frustum (hfov 79, vfov 64 deg).
      for (double x = 2.55; x < 5.0; x += 0.1) {
        if (std::abs(y) + 0.15 > 0.8 * (x - 2.0) || std::abs(z - 1.55) + 0.15 > 0.6 * (x - 2.0))
          continue;
        EXPECT_TRUE(s.map.isFree(Vec3(x, y, z))) << x << " " << y << " " << z;
      }
    }
  }
  // Nothing else in the whole map is occupied: every occupied voxel lies in the wall layer.
  const Index3 d = s.map.dims();
  int occupied = 0;
  for (int z = 0; z < d.z(); ++z)
    for (int y = 0; y < d.y(); ++y)
      for (int x = 0; x < d.x(); ++x) {
        const Index3 g(x, y, z);
        if (!s.map.isOccupiedAt(s.map.linear(g))) continue;
        ++occupied;
        EXPECT_NEAR(s.map.voxelCenter(g).x(), 5.05, 1e-9);
      }
  EXPECT_GT(occupied, 1000);
}

// With our early ray stop (vigo_plus: 2 traversals, cycled grid), a static view leaves a few voxels
// in front of the wall unobserved (rays merge into earlier rays); they must stay a small minority.
// (A fixed pixel grid leaves ~15% after 5 identical frames; the cycled grid and order ~0.6%.)
TEST(OccupancyMap, EarlyRayStopKeepsNearlyAllFreeSpace) {
  WallScene s(test::plusPerceptionStruct().occupancy_map);
  s.frames(5);
  int free = 0, total = 0;
  for (double y = -1.95; y <= 1.95; y += 0.1)
    for (double z = 0.55; z <= 2.55; z += 0.1)
      for (double x = 2.55; x < 5.0; x += 0.1) {
        if (std::abs(y) + 0.15 > 0.8 * (x - 2.0) || std::abs(z - 1.55) + 0.15 > 0.6 * (x - 2.0))
          continue;
        ++total;
        free += s.map.isFree(Vec3(x, y, z)) ? 1 : 0;
      }
  std::printf("free %d of %d in-view voxels in front of the wall\n", free, total);
  EXPECT_GT(total, 1000);
  EXPECT_GE(free, 0.97 * total);
  EXPECT_TRUE(s.map.isOccupied(Vec3(5.05, 0, 1.55)));
}

TEST(OccupancyMap, FourHitFramesMakeAFreshVoxelOccupied) {
  WallScene s;
  s.frames(3);
  EXPECT_FALSE(s.map.isOccupied(Vec3(5.05, 0, 1.55)));
  EXPECT_FALSE(s.map.isUnknown(Vec3(5.05, 0, 1.55)));
  s.frames(1);
  EXPECT_TRUE(s.map.isOccupied(Vec3(5.05, 0, 1.55)));
}

// The released map fuses the latest frame on a 20 Hz timer: of 30 Hz frames it takes two in
// three (a tick at 0, 0.05, 0.1, ... s passed since the last fused one), so a fresh voxel needs
// 6 camera frames for the 4 hits, and with update_rate_hz 0 (vigo_plus) it needs 4. The cameras
// of a rig, with the same time, are fused together.
TEST(OccupancyMap, ReleasedRateFusesTwoFramesInThreeAndEveryCameraOfAFrame) {
  const Vec3 wall(5.05, 0, 1.55);
  const auto framesUntilOccupied = [&](double rate_hz) {
    OccupancyMapConfig c = exactRaycastConfig();
    c.update_rate_hz = rate_hz;
    WallScene s(c);
    std::vector<bool> fused;
    for (int k = 0; k < 12 && !s.map.isOccupied(wall); ++k)
      fused.push_back(s.map.integrateDepthFrame(test::renderDepth(s.boxes, s.pose, k / 30.0)));
    return fused;
  };
  EXPECT_EQ(test::shippedPerceptionStruct().occupancy_map.update_rate_hz, 20.0);
  EXPECT_EQ(framesUntilOccupied(20.0), (std::vector<bool>{true, false, true, true, false, true}));
  EXPECT_EQ(framesUntilOccupied(0.0), (std::vector<bool>(4, true)));

  OccupancyMapConfig c = exactRaycastConfig();
  WallScene rig(c);
  const DepthFrame f = test::renderDepth(rig.boxes, rig.pose, 0.0);
  EXPECT_TRUE(rig.map.integrateDepthFrame(f));
  EXPECT_TRUE(rig.map.integrateDepthFrame(f));  // another camera, the same time
  EXPECT_FALSE(rig.map.integrateDepthFrame(test::renderDepth(rig.boxes, rig.pose, 1.0 / 30.0)));
}

TEST(OccupancyMap, InflationByRobotSize) {
  WallScene s;
  s.frames(5);
  // 0.5 x 0.5 x 0.3 m robot: ceil(0.25 / 0.1) = 3 voxels in x.
  EXPECT_TRUE(s.map.isInflatedOccupied(Vec3(4.75, 0, 1.55)));
  EXPECT_FALSE(s.map.isInflatedOccupied(Vec3(4.65, 0, 1.55)));
  EXPECT_TRUE(s.map.isInflatedOccupiedLine(Vec3(3.0, 0, 1.55), Vec3(6.0, 0, 1.55)));
  EXPECT_FALSE(s.map.isInflatedOccupiedLine(Vec3(3.0, -1, 1.55), Vec3(4.5, 1, 1.55)));
  // Outside the map: occupied, not unknown; unknown space is free for planning.
  EXPECT_TRUE(s.map.isInflatedOccupied(Vec3(-5, 0, 1)));
  EXPECT_FALSE(s.map.isUnknown(Vec3(-5, 0, 1)));
  EXPECT_TRUE(s.map.isUnknown(Vec3(10, 0, 1)));
  EXPECT_FALSE(s.map.isInflatedOccupied(Vec3(10, 0, 1)));
}

TEST(OccupancyMap, ClearingAnOccupiedVoxelUpdatesInflation) {
  WallScene s;
  s.frames(5);
  // Remove the whole wall layer: no inflation may remain.
  Index3 lo, hi;
  ASSERT_TRUE(s.map.indexRange(Vec3(5.0, -6, 0), Vec3(5.1, 6, 3), lo, hi));
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) s.map.clearVoxel(s.map.linear(Index3(x, y, z)));
  EXPECT_FALSE(s.map.isOccupied(Vec3(5.05, 0, 1.55)));
  EXPECT_TRUE(s.map.isFree(Vec3(5.05, 0, 1.55)));
  EXPECT_FALSE(s.map.isInflatedOccupied(Vec3(4.85, 0, 1.55)));
}

TEST(OccupancyMap, InvalidPixelsAreFreeRaysUpToTheRaycastLength) {
  OccupancyMap map(test::shippedPerceptionStruct().occupancy_map, test::testWorld());
  const DepthFrame f = test::renderDepth({}, test::levelCameraPose(Vec3(2.0, 0.0, 1.55), 0.0), 0.0);
  map.integrateDepthFrame(f);
  EXPECT_TRUE(map.isFree(Vec3(6.85, 0.0, 1.55)));     // 4.85 m away
  EXPECT_TRUE(map.isUnknown(Vec3(7.25, 0.0, 1.55)));  // beyond 5 m
  EXPECT_FALSE(map.isOccupied(Vec3(6.95, 0.0, 1.55)));
  EXPECT_TRUE(map.isUnknown(Vec3(0.5, 0.0, 1.55)));  // behind the camera
}

TEST(OccupancyMap, ObstacleThatMovesAwayIsClearedByRays) {
  WallScene s;
  s.boxes = {makeBox(Vec3(4.05, -0.5, 0), Vec3(4.5, 0.5, 3)),
             makeBox(Vec3(5.05, -6, 0), Vec3(5.5, 6, 3))};
  s.frames(6);
  EXPECT_TRUE(s.map.isOccupied(Vec3(4.05, 0, 1.55)));
  s.boxes = {makeBox(Vec3(5.05, -6, 0), Vec3(5.5, 6, 3))};
  s.frames(4);
  EXPECT_FALSE(s.map.isOccupied(Vec3(4.05, 0, 1.55)));
  EXPECT_TRUE(s.map.isOccupied(Vec3(5.05, 0, 1.55)));
}

// Our early ray stop (vigo_plus) with a camera that does not move (a hovering drone): the voxels
// a person leaves must still be cleared. Traced in the same order every frame, the rays would
// stop at the same voxels every frame, and some of the person's voxels would never be
// traversed again (ghosts in the static map); cycle_skip_offset moves the pixel grid and the
// tracing order from frame to frame.
int ghostVoxelsAfterAPersonLeaves(const OccupancyMapConfig& cfg, const Vec3& person_near_corner) {
  WallScene s(cfg);
  const Box3 person = makeBox(person_near_corner, person_near_corner + Vec3(0.5, 0.5, 1.8));
  const Box3 wall = makeBox(Vec3(5.05, -6, 0), Vec3(5.5, 6, 3));
  const auto occupied_in_person = [&] {
    int n = 0;
    Index3 lo, hi;
    EXPECT_TRUE(s.map.indexRange(person.min(), person.max(), lo, hi));
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int x = lo.x(); x <= hi.x(); ++x)
          n += s.map.isOccupiedAt(s.map.linear(Index3(x, y, z))) ? 1 : 0;
    return n;
  };
  s.boxes = {person, wall};
  s.frames(10);
  EXPECT_GT(occupied_in_person(), 20) << "the person was mapped";
  s.boxes = {wall};
  s.frames(30);  // one second at 30 Hz
  return occupied_in_person();
}

TEST(OccupancyMap, PersonThatLeavesIsClearedWithOurRayStopAndAStillCamera) {
  const OccupancyMapConfig plus = test::plusPerceptionStruct().occupancy_map;
  ASSERT_TRUE(plus.cycle_skip_offset);
  ASSERT_GT(plus.raycast_stop_traversals, 0);
  OccupancyMapConfig fixed_grid = plus;
  fixed_grid.cycle_skip_offset = false;
  int fixed_total = 0;
  for (const Vec3& corner : {Vec3(3.05, -0.25, 0), Vec3(3.05, 0.35, 0), Vec3(3.55, -0.85, 0),
                             Vec3(4.05, 0.45, 0), Vec3(2.85, -0.55, 0)}) {
    EXPECT_EQ(ghostVoxelsAfterAPersonLeaves(plus, corner), 0) << corner.transpose();
    fixed_total += ghostVoxelsAfterAPersonLeaves(fixed_grid, corner);
  }
  // The scene does show the problem: a fixed grid leaves ghosts.
  EXPECT_GT(fixed_total, 0);
}

}  // namespace
}  // namespace vigo

namespace vigo {

// The AVX2 ray ends give the same map as the scalar code, voxel for voxel, for both ray stop
// settings and the moving pixel grid, on a noisy flight that looks out of the map's side and
// top (ends moved onto the boundary) and past the raycast length.
TEST(OccupancyMap, SimdRayEndsGiveTheScalarMapBitForBit) {
  for (const bool ours : {false, true}) {
    OccupancyMapConfig c = test::shippedPerceptionStruct().occupancy_map;
    if (ours) {
      c.raycast_stop_traversals = 2;
      c.cycle_skip_offset = true;
    }
    const Box3 world = test::makeBox(Vec3(-2, -3, 0), Vec3(12, 3, 2.5));
    OccupancyMap simd(c, world), scalar(c, world);
    const std::vector<Box3> boxes{test::makeBox(Vec3(6.0, -1.0, 0), Vec3(6.4, -0.6, 2.0)),
                                  test::makeBox(Vec3(9.0, 0.5, 0), Vec3(9.5, 1.0, 1.8)),
                                  test::makeBox(Vec3(-2, -3.5, -0.5), Vec3(14, 3.5, 0))};
    test::DepthNoise noise;
    noise.enabled = true;
    Rng rng(3);
    for (int i = 0; i < 12; ++i) {
      const DepthFrame f = test::renderDepth(
          boxes, test::levelCameraPose(Vec3(0.3 * i, 0.1 * i - 0.5, 1.0 + 0.1 * i), 0.25 * i - 1.0),
          i / 30.0, test::d435Intrinsics(), noise, &rng);
      OccupancyMap::setSimdAllowed(true);
      simd.integrateDepthFrame(f);
      OccupancyMap::setSimdAllowed(false);
      scalar.integrateDepthFrame(f);
      OccupancyMap::setSimdAllowed(true);
      ASSERT_EQ(simd.lastUpdatedVoxelCount(), scalar.lastUpdatedVoxelCount()) << i;
    }
    const Index3 d = simd.dims();
    for (int li = 0; li < d.x() * d.y() * d.z(); ++li) {
      ASSERT_EQ(simd.isOccupiedAt(li), scalar.isOccupiedAt(li)) << li;
      ASSERT_EQ(simd.hitInLastFrame(li), scalar.hitInLastFrame(li)) << li;
      const Index3 g(li % d.x(), (li / d.x()) % d.y(), li / (d.x() * d.y()));
      const Vec3 p = simd.voxelCenter(g);
      ASSERT_EQ(simd.isUnknown(p), scalar.isUnknown(p)) << li;
      ASSERT_EQ(simd.isInflatedOccupied(p), scalar.isInflatedOccupied(p)) << li;
    }
  }
}

namespace {

// The voxels of a person whose near face is 0.35 m in front of the camera that one frame hits.
int hitVoxelsOfACloserPerson(double depth_min_m) {
  OccupancyMapConfig c = test::plusPerceptionStruct().occupancy_map;
  c.depth_min_m = depth_min_m;
  OccupancyMap map(c, test::testWorld());
  const Box3 person = makeBox(Vec3(2.35, -0.25, 0.0), Vec3(2.85, 0.25, 1.8));
  map.integrateDepthFrame(
      test::renderDepth({person}, test::levelCameraPose(Vec3(2.0, 0.0, 1.2), 0.0), 0.0));
  Index3 lo, hi;
  EXPECT_TRUE(map.indexRange(person.min(), person.max(), lo, hi));
  int n = 0;
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x) n += map.hitInLastFrame(map.linear(Index3(x, y, z)));
  return n;
}

}  // namespace

// ViGO's map takes depth from 0.5 m: a person closer than that leaves no voxel, so neither the
// fusion nor the tracker can see it. From the camera's own 0.2 m (EGO-Planner's grid map) it
// is mapped up to the drone.
TEST(OccupancyMap, APersonNearerThanTheDepthMinimumLeavesNoVoxel) {
  EXPECT_EQ(hitVoxelsOfACloserPerson(0.5), 0);
  EXPECT_GT(hitVoxelsOfACloserPerson(0.2), 20);
}

}  // namespace vigo
