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

// side_cut_width_m (ours): a person partly beyond the image's left edge (a level camera at the
// origin looking along +x sees y <= 1.657 m at 2 m) is a 0.16 m sliver; the completion grows
// it to the shoulder width past the cut edge and away from the camera, keeping the edge the
// image does not cut. With the edge test, a surface that continues into the image past the
// sliver's inner edge (a wall the detector cut) is left alone.
struct SliverAtTheLeftEdge {
  explicit SliverAtTheLeftEdge(bool wall) {
    std::vector<Box3> scene{test::groundSlab(), test::makeBox(Vec3(6, -6, 0), Vec3(6.2, 6, 2.5))};
    scene.push_back(wall ? test::makeBox(Vec3(2.0, 1.0, 0), Vec3(2.1, 4.0, 1.8))
                         : test::personBox(2.25, 1.75));
    frame = test::renderDepth(scene, test::levelCameraPose(Vec3(0, 0, 1), 0.0), 0.0);
    // What the camera sees of each: the person's near face and its right side (up to its far
    // corner, column 88); the wall's face, which goes on past the piece's column 30.
    FusedObstacle f;
    f.box = test::makeBox(Vec3(2.0, 1.5, 0.0), Vec3(wall ? 2.1 : 2.5, 1.657, 1.8));
    f.proposal.u_min = 0;
    f.proposal.u_max = wall ? 30 : 88;
    f.proposal.v_min = 86;
    f.proposal.v_max = 433;
    fused.push_back(f);
    FusedObstacle middle = f;  // a box well inside the view
    middle.box = test::makeBox(Vec3(4.0, -0.1, 0.0), Vec3(4.1, 0.06, 1.8));
    middle.proposal.u_min = 313;
    middle.proposal.u_max = 330;
    fused.push_back(middle);
  }
  std::vector<FusedObstacle> complete(double jump_m) const {
    MapDepthFusionConfig c = test::plusPerceptionStruct().map_depth_fusion;
    c.side_cut_width_m = 0.5;
    c.side_cut_edge_jump_m = jump_m;
    std::vector<FusedObstacle> out = fused;
    MapDepthFusion(c).completeSideCuts(out, frame);
    return out;
  }
  DepthFrame frame;
  std::vector<FusedObstacle> fused;
};

TEST(MapDepthFusion, ASliverAtTheImagesSideIsGrownToAPersonsWidth) {
  const SliverAtTheLeftEdge person(false);
  for (const double jump : {0.0, 0.3}) {
    const auto out = person.complete(jump);
    ASSERT_EQ(out.size(), 2u);
    const Box3& b = out[0].box;
    EXPECT_NEAR(b.min().y(), 1.5, 1e-9);  // the uncut edge
    EXPECT_NEAR(b.max().y(), 2.0, 1e-9);  // past the cut one, out of the view
    EXPECT_NEAR(b.min().x(), 2.0, 1e-9);  // the near edge
    EXPECT_NEAR(b.max().x(), 2.5, 1e-9);  // away from the camera
    EXPECT_NEAR(b.size.z(), 1.8, 1e-9);
    EXPECT_TRUE(out[1].box.center.isApprox(person.fused[1].box.center));
    EXPECT_TRUE(out[1].box.size.isApprox(person.fused[1].box.size));
  }
  // Off: nothing changes.
  MapDepthFusionConfig c = test::plusPerceptionStruct().map_depth_fusion;
  std::vector<FusedObstacle> out = person.fused;
  MapDepthFusion(c).completeSideCuts(out, person.frame);
  EXPECT_TRUE(out[0].box.size.isApprox(person.fused[0].box.size));
}

TEST(MapDepthFusion, APieceOfAWallAtTheImagesSideIsNotCompletedWithTheEdgeTest) {
  const SliverAtTheLeftEdge wall(true);
  EXPECT_NEAR(wall.complete(0.0)[0].box.size.y(), 0.5, 1e-9);  // no test: grown like a person
  const auto out = wall.complete(0.3);
  EXPECT_TRUE(out[0].box.center.isApprox(wall.fused[0].box.center));
  EXPECT_TRUE(out[0].box.size.isApprox(wall.fused[0].box.size));
}

// side_cut_moved_in_fraction (ours): the completion only for a sliver that stands where the
// camera saw free space a moment ago (the fraction measured on the sliver itself).
TEST(MapDepthFusion, ASliverIsCompletedOnlyWithMovedInEvidence) {
  const SliverAtTheLeftEdge person(false);
  MapDepthFusionConfig c = test::plusPerceptionStruct().map_depth_fusion;
  c.side_cut_width_m = 0.5;
  c.moved_in_window_s = 1.0;
  c.side_cut_moved_in_fraction = 0.5;
  std::vector<FusedObstacle> moved = person.fused;
  moved[0].hit_voxels = 20;
  moved[0].moved_in_voxels = 18;
  MapDepthFusion(c).completeSideCuts(moved, person.frame);
  EXPECT_NEAR(moved[0].box.size.y(), 0.5, 1e-9);
  std::vector<FusedObstacle> stayed = person.fused;  // a wall's end: never stood in free space
  stayed[0].hit_voxels = 20;
  stayed[0].moved_in_voxels = 2;
  MapDepthFusion(c).completeSideCuts(stayed, person.frame);
  EXPECT_TRUE(stayed[0].box.size.isApprox(person.fused[0].box.size));
}

// occluder_jump_m (ours): a person at (4, 0) whose right half (y < 0) a nearer pillar hides
// from a level camera at the origin looking along +x shows 0.25 m of its 0.5 m width (image
// columns 294-320; the pillar's face at x = 2 fills columns 320-436). The fused box of that
// part fails the shape test's width bounds. Its right side borders the nearer pillar, so it
// is a cut there: the widths are lower bounds and the box is a person. A pole of the same
// 0.25 m standing free has no occluded side and stays no person.
struct HalfHiddenPerson {
  explicit HalfHiddenPerson(bool pillar) {
    std::vector<Box3> scene{test::groundSlab(), test::makeBox(Vec3(6, -6, 0), Vec3(6.2, 6, 2.5))};
    scene.push_back(pillar ? test::personBox(4.0, 0.0)
                           : test::makeBox(Vec3(3.75, 0.0, 0.0), Vec3(4.25, 0.25, 1.8)));
    if (pillar) scene.push_back(test::makeBox(Vec3(2.0, -0.6, 0.0), Vec3(2.3, 0.0, 2.5)));
    frame = test::renderDepth(scene, test::levelCameraPose(Vec3(0, 0, 1), 0.0), 0.0);
    FusedObstacle f;  // the visible face of the visible part, squared as vigo_plus does
    f.box = test::makeBox(Vec3(3.75, 0.0, 0.0), Vec3(4.0, 0.25, 1.8));
    f.proposal.u_min = 290;
    f.proposal.u_max = 324;  // the u-depth box reaches a few of the pillar's columns
    f.proposal.v_min = 160;
    f.proposal.v_max = 340;
    fused.push_back(f);
  }
  FusedObstacle marked(double jump_m) const {
    MapDepthFusionConfig c = test::plusPerceptionStruct().map_depth_fusion;
    c.occluder_jump_m = jump_m;
    std::vector<FusedObstacle> out = fused;
    MapDepthFusion(c).markOccludedSides(out, frame);
    return out[0];
  }
  static bool personShaped(const FusedObstacle& f) {
    ViewCut cut;  // well inside the view
    cut.occluded_left = f.occluded_left;
    cut.occluded_right = f.occluded_right;
    return DynamicObstacleFilter(test::plusPerceptionStruct().dynamic_filter)
        .isPersonShaped(f.box, cut);
  }
  DepthFrame frame;
  std::vector<FusedObstacle> fused;
};

TEST(MapDepthFusion, APersonHalfHiddenByAPillarIsCutThereNotThin) {
  const HalfHiddenPerson s(true);
  const FusedObstacle off = s.marked(0.0);
  EXPECT_FALSE(off.occluded_left || off.occluded_right);
  EXPECT_FALSE(HalfHiddenPerson::personShaped(off));  // 0.25 m wide: too thin without the key
  const FusedObstacle on = s.marked(0.3);
  EXPECT_TRUE(on.occluded_right);  // the pillar, 1.75 m nearer
  EXPECT_FALSE(on.occluded_left);  // the wall beyond, farther
  EXPECT_TRUE(HalfHiddenPerson::personShaped(on));
  // A nearer surface that is not nearer by the jump is no occluder.
  EXPECT_FALSE(s.marked(2.0).occluded_right);
}

TEST(MapDepthFusion, AThinPoleStandingFreeHasNoOccludedSide) {
  const HalfHiddenPerson s(false);
  const FusedObstacle on = s.marked(0.3);
  EXPECT_FALSE(on.occluded_left || on.occluded_right);
  EXPECT_FALSE(HalfHiddenPerson::personShaped(on));
}

}  // namespace
}  // namespace vigo
