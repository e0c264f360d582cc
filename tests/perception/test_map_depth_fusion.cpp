// Map-depth fusion with proposal splitting: a u-depth proposal that holds a person together
// with the wall behind it.
#include <gtest/gtest.h>

#include "perception/map_depth_fusion.h"
#include "test_support.h"

namespace vigo {
namespace {

// A person at (4.5, 0.5) one metre in front of a 2.5 m wall facing the camera, mapped from
// five identical frames (occupied and seen in the last one); the proposal is the merged
// box of both, wider than the raw width limit in x and in y.
struct PersonBeforeWall {
  PersonBeforeWall() : map(test::plusPerceptionStruct().occupancy_map, test::testWorld()) {
    const std::vector<Box3> scene{test::groundSlab(),
                                  test::makeBox(Vec3(5.5, -3, 0), Vec3(5.7, 3, 2.5)),
                                  test::personBox(4.5, 0.5)};
    const DepthFrame f = test::renderDepth(scene, test::levelCameraPose(camera, 0.0), 0.0);
    for (int i = 0; i < 5; ++i) map.integrateDepthFrame(f);
    merged.world_box = test::makeBox(Vec3(4.2, -0.5, 0.0), Vec3(5.8, 1.5, 2.5));
  }
  std::vector<FusedObstacle> fuse(bool split) const {
    MapDepthFusionConfig c = test::plusPerceptionStruct().map_depth_fusion;
    c.split_components = split;
    return MapDepthFusion(c).refine({merged}, map, nullptr, camera);
  }
  Vec3 camera{0.0, 0.0, 1.0};
  OccupancyMap map;
  RegionProposal merged;
};

TEST(MapDepthFusion, MergedPersonAndWallIsDroppedWithoutSplitting) {
  const PersonBeforeWall s;
  EXPECT_TRUE(s.fuse(false).empty());  // released: too wide, dropped with the person in it
}

TEST(MapDepthFusion, SplittingFindsThePersonWithItsOwnHeight) {
  const PersonBeforeWall s;
  const auto fused = s.fuse(true);
  // The wall's piece reaches the edge of the search region: dropped. The person remains (with,
  // from the current frame's hits, a stray column of its grazed side face: not person-shaped).
  const DynamicObstacleFilter filter(test::plusPerceptionStruct().dynamic_filter);
  std::vector<Box3> people;
  for (const FusedObstacle& f : fused)
    if (filter.isPersonShaped(f.box)) people.push_back(f.box);
  ASSERT_EQ(people.size(), 1u);
  ASSERT_LE(fused.size(), 2u);
  const Box3& b = people[0];
  EXPECT_NEAR(b.center.x(), 4.5, 0.11);
  EXPECT_NEAR(b.center.y(), 0.5, 0.11);
  EXPECT_NEAR(b.size.x(), 0.5, 0.11);
  EXPECT_NEAR(b.size.y(), 0.5, 0.11);
  // From the ground to the person's top voxel, not the wall's 2.5 m (nor the 1.9 m clamp).
  EXPECT_NEAR(b.size.z(), 1.8, 0.1);
  EXPECT_NEAR(b.center.z(), 0.9, 0.05);
}

}  // namespace
}  // namespace vigo
