// A rig of several depth cameras (a method's `sensor_rig`): every camera's frame feeds the map
// and the detector, and one object seen by two cameras is one box for the tracker.
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.h"

namespace vigo {
namespace {

constexpr double kRate = 30.0;

// A still drone at (3, 0, 1) facing +x, and a person walking along +x at 1 m/s 2.5 m to its
// left: always 59-121 deg off the forward camera's axis (it sees +-39.6 deg), inside the view
// of a second camera turned 90 deg. Returns the frames in which a moving obstacle was reported
// and the last report's velocity.
struct SideWalk {
  int frames_dynamic{0};
  Vec3 last_velocity{Vec3::Zero()};
};

SideWalk walkBeside(bool with_side_camera) {
  VisionPerception p(test::plusPerceptionStruct(), test::testWorld());
  Rng rng(3);
  test::DepthNoise dn;
  const Vec3 cam(3.0, 0.0, 1.0);
  SideWalk r;
  for (int i = 0; i < 90; ++i) {
    const double t = i / kRate;
    const std::vector<Box3> scene{
        test::groundSlab(), test::makeBox(Vec3(9, -6, 0), Vec3(9.5, 6, 3)),
        test::makeBox(Vec3(-2, 5.5, 0), Vec3(18, 6, 3)), test::personBox(1.5 + t, 2.5)};
    const DepthFrame front = test::renderDepth(scene, test::levelCameraPose(cam, 0.0), t,
                                               test::d435Intrinsics(), dn, &rng);
    const DepthFrame side = test::renderDepth(scene, test::levelCameraPose(cam, M_PI / 2), t,
                                              test::d435Intrinsics(), dn, &rng);
    PerceptionInput in;
    in.frame = &front;
    if (with_side_camera) in.rig_frames.push_back(&side);
    p.processFrame(in);
    const std::vector<DynamicObstacle> dyn = p.dynamicObstacles();
    if (!dyn.empty()) {
      ++r.frames_dynamic;
      r.last_velocity = dyn.front().velocity;
    }
  }
  return r;
}

TEST(SensorRig, APersonBesideTheDroneIsTrackedOnlyWithTheSideCamera) {
  const SideWalk alone = walkBeside(false);
  EXPECT_EQ(alone.frames_dynamic, 0);
  const SideWalk rig = walkBeside(true);
  EXPECT_GT(rig.frames_dynamic, 30);
  EXPECT_LT((rig.last_velocity - Vec3(1, 0, 0)).norm(), 0.3) << rig.last_velocity.transpose();
}

TEST(SensorRig, OneObjectSeenByTwoCamerasIsOneBox) {
  // A person at the seam of two views: the forward camera sees its right part cut at the
  // image's left side, the turned camera its left part cut at its right side.
  const ViewCut at_left{0, 300, 40, 40}, at_right{250, 0, 40, 40};
  std::vector<RigBox> boxes{{test::makeBox(Vec3(2.0, 1.0, 0), Vec3(2.3, 1.5, 1.8)), at_left, 0},
                            {test::makeBox(Vec3(2.2, 1.1, 0), Vec3(2.5, 1.4, 1.7)), at_right, 1},
                            // The forward camera's neighbour of it, apart in its own image:
                            // the detector separated them, the merge leaves them apart.
                            {test::makeBox(Vec3(2.0, 1.55, 0), Vec3(2.4, 2.0, 1.8)), at_left, 0},
                            // Far from both: another object of the turned camera.
                            {test::makeBox(Vec3(0.0, 4.0, 0), Vec3(0.4, 4.4, 1.8)), at_right, 1}};
  mergeAcrossCameras(boxes);
  ASSERT_EQ(boxes.size(), 3u);
  // The first two became their union, no longer cut at either side; the top and bottom stay.
  EXPECT_NEAR((boxes[0].box.min() - Vec3(2.0, 1.0, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR((boxes[0].box.max() - Vec3(2.5, 1.5, 1.8)).norm(), 0, 1e-12);
  EXPECT_EQ(boxes[0].cut.left, 250);
  EXPECT_EQ(boxes[0].cut.right, 300);
  EXPECT_EQ(boxes[0].cut.top, 40);
  // The neighbour comes within the gap of the union (y = 1.5 against 1.55), but both are the
  // forward camera's: left apart. So is the far box.
  EXPECT_NEAR(boxes[1].box.center.y(), 1.775, 1e-12);
  EXPECT_NEAR(boxes[2].box.center.x(), 0.2, 1e-12);
}

}  // namespace
}  // namespace vigo
