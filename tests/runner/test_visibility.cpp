// The ground-truth view tests of the bench (bench/visibility.h) on hand-made depth frames.
#include <gtest/gtest.h>

#include "runner/visibility.h"

namespace vigo {

namespace {
DynamicObstacle at(double x, double y) {
  DynamicObstacle o;
  o.position = Vec3(x, y, 0.9);
  o.size = Vec3(0.5, 0.5, 1.8);
  return o;
}

// A frame of a camera at the origin looking along +x (world), every pixel at depth `z`.
DepthFrame flatFrame(float z) {
  DepthFrame f;
  f.world_T_camera = Iso3::Identity();
  f.world_T_camera.linear() = bodyToOpticalRotation();
  f.world_T_camera.translation() = Vec3(0, 0, 0.9);
  f.depth_m.assign(static_cast<std::size_t>(f.intrinsics.width) * f.intrinsics.height, z);
  return f;
}

}  // namespace

TEST(Visibility, ViewTestSeesAnEdgeOfAPersonWhoseCentreIsHidden) {
  const DynamicObstacle p = at(4.0, 0.0);
  // Nothing nearer than the person: in view.
  EXPECT_EQ(obstaclesVisible(flatFrame(4.0f), {p}), std::vector<bool>{true});
  // Behind a wall at 2 m: not in view; out of the depth range or behind the camera: not in view.
  EXPECT_EQ(obstaclesVisible(flatFrame(2.0f), {p}), std::vector<bool>{false});
  EXPECT_EQ(obstaclesVisible(flatFrame(4.0f), {at(-3.0, 0.0), at(12.0, 0.0)}),
            (std::vector<bool>{false, false}));
  // A pole hides the centre column only: the centre test misses the person, the edges see it.
  DepthFrame f = flatFrame(4.0f);
  const CameraIntrinsics& k = f.intrinsics;
  for (int v = 0; v < k.height; ++v)
    for (int u = static_cast<int>(k.cx) - 3; u <= static_cast<int>(k.cx) + 3; ++u)
      f.depth_m[v * k.width + u] = 1.0f;
  EXPECT_EQ(obstaclesInView(f, {p}, 10.0), std::vector<bool>{false});
  EXPECT_EQ(obstaclesVisible(f, {p}), std::vector<bool>{true});
}

TEST(Visibility, TheCentreTestOfTableOneKeepsItsRange) {
  EXPECT_EQ(obstaclesInView(flatFrame(4.0f), {at(4.0, 0.0)}, 5.0), std::vector<bool>{true});
  EXPECT_EQ(obstaclesInView(flatFrame(4.0f), {at(4.0, 0.0)}, 3.0), std::vector<bool>{false});
  EXPECT_EQ(obstaclesInView(flatFrame(2.0f), {at(4.0, 0.0)}, 5.0), std::vector<bool>{false});
}

}  // namespace vigo
