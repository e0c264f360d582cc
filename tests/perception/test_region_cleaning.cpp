#include <gtest/gtest.h>

#include "test_support.h"

namespace vigo {
namespace {

// Occupied voxels (centres) inside a world box.
int occupiedIn(const OccupancyMap& map, const Vec3& lo_p, const Vec3& hi_p) {
  Index3 lo, hi;
  if (!map.indexRange(lo_p, hi_p, lo, hi)) return 0;
  int n = 0;
  for (int z = lo.z(); z <= hi.z(); ++z)
    for (int y = lo.y(); y <= hi.y(); ++y)
      for (int x = lo.x(); x <= hi.x(); ++x)
        n += map.isOccupiedAt(map.linear(Index3(x, y, z))) ? 1 : 0;
  return n;
}

// A person walks across the view of a static camera; then the camera turns away, so its rays
// can no longer clear what the person left behind. Only dynamic-region cleaning can.
// The wall stands at wall_x (0.8 m behind the person by default: the released detector, which
// does not split proposals, merges the two into one too-wide box and never sees the person).
// With `noise`, the D435i stereo noise (the released footprint of a person seen face-on is
// person-shaped only because noise spreads its depth over several voxels: noise-free it is
// one voxel deep and its square footprint, the mean of the two extents, below the 0.4 m limit).
template <class P>
void runPassage(P& p, double wall_x = 4.8, bool noise = false) {
  PerceptionInput in;
  const Vec3 cam(0.0, 0.0, 1.0);
  Rng rng(3);
  test::DepthNoise dn;
  dn.enabled = noise;
  for (int i = 0; i < 90; ++i) {
    const double t = i / 30.0;
    const std::vector<Box3> scene{test::groundSlab(),
                                  test::makeBox(Vec3(wall_x, -6, 0), Vec3(wall_x + 0.5, 6, 3)),
                                  test::personBox(4.0, -2.0 + t)};
    const DepthFrame f = test::renderDepth(scene, test::levelCameraPose(cam, 0.0), t,
                                           test::d435Intrinsics(), dn, &rng);
    in.frame = &f;
    p.processFrame(in);
  }
  for (int i = 90; i < 100; ++i) {
    const DepthFrame f =
        test::renderDepth({test::groundSlab()}, test::levelCameraPose(cam, M_PI), i / 30.0);
    in.frame = &f;
    p.processFrame(in);
  }
}

TEST(RegionCleaning, VoxelsOnTheObstaclePathAreFreeAgain) {
  const Vec3 path_lo(3.4, -2.5, 0.25), path_hi(4.6, 1.5, 2.0);

  MapOnlyPerception map_only(test::shippedPerceptionStruct().occupancy_map, test::testWorld());
  runPassage(map_only);
  // Without cleaning the person's last position stays in the map.
  EXPECT_GT(occupiedIn(map_only.occupancyMap(), path_lo, path_hi), 20);

  VisionPerception vision(test::plusPerceptionStruct(), test::testWorld());
  runPassage(vision);
  EXPECT_EQ(occupiedIn(vision.occupancyMap(), path_lo, path_hi), 0);
  // The wall behind stays, and the cleaned voxels are known free, not unknown.
  EXPECT_GT(occupiedIn(vision.occupancyMap(), Vec3(4.8, -1, 0.5), Vec3(4.9, 1, 1.5)), 0);
  EXPECT_TRUE(vision.occupancyMap().isFree(Vec3(3.85, 0.95, 1.0)));
}

TEST(RegionCleaning, ReleasedPipelineCleansThePathOfAPersonAwayFromWalls) {
  const Vec3 path_lo(3.4, -2.5, 0.25), path_hi(4.6, 1.5, 2.0);
  MapOnlyPerception map_only(test::shippedPerceptionStruct().occupancy_map, test::testWorld());
  runPassage(map_only, 9.0, true);
  EXPECT_GT(occupiedIn(map_only.occupancyMap(), path_lo, path_hi), 20);
  VisionPerception vision(test::shippedPerceptionStruct(), test::testWorld());
  runPassage(vision, 9.0, true);
  EXPECT_EQ(occupiedIn(vision.occupancyMap(), path_lo, path_hi), 0);
}

TEST(RegionCleaning, CleanHistoryFreesPastBoxesAndRemembersThem) {
  OccupancyMap map(test::shippedPerceptionStruct().occupancy_map, test::testWorld());
  const std::vector<Box3> scene{test::makeBox(Vec3(4.05, -0.25, 0), Vec3(4.5, 0.25, 1.8))};
  const DepthFrame f = test::renderDepth(scene, test::levelCameraPose(Vec3(0, 0, 1), 0.0), 0.0);
  for (int i = 0; i < 5; ++i) map.integrateDepthFrame(f);
  ASSERT_TRUE(map.isOccupied(Vec3(4.05, 0.0, 1.0)));
  DynamicRegionCleaner cleaner(test::shippedPerceptionStruct().region_cleaning, map);
  std::deque<Box3> history{test::personBox(4.2, 0.0)};
  EXPECT_GT(cleaner.cleanHistory(history, map), 0);
  EXPECT_FALSE(map.isOccupied(Vec3(4.05, 0.0, 1.0)));
  EXPECT_FALSE(map.isInflatedOccupied(Vec3(3.6, 0.0, 1.0)));
  Index3 g;
  ASSERT_TRUE(map.toIndex(Vec3(4.05, 0.0, 1.0), g));
  EXPECT_TRUE(cleaner.wasCleaned(map.linear(g)));
}

}  // namespace
}  // namespace vigo
