// The u-depth detector leaves the floor out: a floor alone gives no proposal, and a person
// standing on it is proposed at its place.
#include <gtest/gtest.h>

#include "perception/udepth_detector.h"
#include "test_support.h"

namespace vigo {

TEST(UDepthFloor, FloorAloneGivesNoProposalAndPersonIsFound) {
  const Iso3 pose = test::levelCameraPose(Vec3(0, 0, 1.1), 0.0);
  const DepthFrame floor_only =
      test::renderDepth({test::groundSlab()}, pose, 0.0, test::d435Intrinsics());
  UDepthDetectorConfig with_filter;
  with_filter.drop_ground = true;  // ours (vigo_plus), below ground_height_m 0.2
  EXPECT_TRUE(UDepthDetector(with_filter).detect(floor_only).empty());

  const DepthFrame person = test::renderDepth({test::groundSlab(), test::personBox(4.0, 0.5)}, pose,
                                              0.0, test::d435Intrinsics());
  const auto proposals = UDepthDetector(with_filter).detect(person);
  ASSERT_EQ(proposals.size(), 1u);
  EXPECT_NEAR(proposals[0].world_box.center.y(), 0.5, 0.15);
  EXPECT_NEAR(proposals[0].world_box.size.y(), 0.5, 0.2);
}

}  // namespace vigo
